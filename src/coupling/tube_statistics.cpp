#include "coupling/tube_statistics.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace ember::coupling {
namespace {

unsigned wall_index(const dem::WallSet& walls, const std::string& patch) {
  for (std::size_t w = 0; w < walls.walls.size(); ++w) {
    if (walls.walls[w].name == patch) return static_cast<unsigned>(w);
  }
  throw InputError(fmt::format(
      "tube: patch '{}' is not a DEM wall; list it under walls: with thermal: fixed", patch));
}

}  // namespace

TubeStatistics::TubeStatistics(const CoupledSolver& solver, const std::string& patch,
                               const Vec2& centre, int bins, double wall_temperature,
                               std::int64_t block_samples)
    : bins_(solver.flow().mesh(), patch, centre, solver.settings().void_fraction.depth, bins),
      tube_wall_(wall_index(solver.dem().walls(), patch)),
      wall_temperature_(wall_temperature),
      blocks_(block_samples) {
  const auto n = static_cast<std::size_t>(bins);
  sum_.solids_fraction.assign(n, 0.0);
  sum_.h_gas.assign(n, 0.0);
  sum_.h_particle.assign(n, 0.0);
}

TubeSample TubeStatistics::sample(const CoupledSolver& solver) const {
  TubeSample s;
  const std::vector<double>& alpha = solver.void_fraction().void_fraction();
  s.bed_temperature = bed_gas_temperature(solver.flow().mesh(), alpha, solver.gas_temperature());
  s.solids_fraction = bins_.solids_fraction(alpha);
  s.h_gas = bins_.gas_tube_h(solver.wall_heat_flux(), wall_temperature_, s.bed_temperature);
  s.h_particle = bins_.particle_tube_h(solver.dem().walls(), tube_wall_, solver.feature_heat_rate(),
                                       wall_temperature_, s.bed_temperature);
  return s;
}

void TubeStatistics::accumulate(const TubeSample& s) {
  for (std::size_t b = 0; b < sum_.h_gas.size(); ++b) {
    sum_.solids_fraction[b] += s.solids_fraction[b];
    sum_.h_gas[b] += s.h_gas[b];
    sum_.h_particle[b] += s.h_particle[b];
  }
  sum_.bed_temperature += s.bed_temperature;
  ++count_;
  blocks_.add({tube_average(s.solids_fraction), tube_average(s.h_gas), tube_average(s.h_particle)});
}

TubeSample TubeStatistics::mean() const {
  TubeSample m = sum_;
  const double w = count_ > 0 ? 1.0 / static_cast<double>(count_) : 0.0;
  for (std::size_t b = 0; b < m.h_gas.size(); ++b) {
    m.solids_fraction[b] *= w;
    m.h_gas[b] *= w;
    m.h_particle[b] *= w;
  }
  m.bed_temperature *= w;
  return m;
}

double TubeStatistics::tube_average(const std::vector<double>& per_bin) const {
  double sum = 0, area = 0;
  for (std::size_t b = 0; b < per_bin.size(); ++b) {
    sum += per_bin[b] * bins_.area()[b];
    area += bins_.area()[b];
  }
  return area > 0 ? sum / area : 0.0;
}

std::vector<double> TubeStatistics::sums() const {
  std::vector<double> out = sum_.solids_fraction;
  out.insert(out.end(), sum_.h_gas.begin(), sum_.h_gas.end());
  out.insert(out.end(), sum_.h_particle.begin(), sum_.h_particle.end());
  out.push_back(sum_.bed_temperature);
  return out;
}

void TubeStatistics::restore(const std::vector<double>& sums, std::int64_t count) {
  const std::size_t n = sum_.h_gas.size();
  if (sums.size() != 3 * n + 1) {
    throw InputError(
        fmt::format("tube statistics: {} sums saved, {} bins need {}", sums.size(), n, 3 * n + 1));
  }
  const auto part = [&](std::size_t k) {
    return std::vector<double>(sums.begin() + static_cast<std::ptrdiff_t>(k * n),
                               sums.begin() + static_cast<std::ptrdiff_t>((k + 1) * n));
  };
  sum_.solids_fraction = part(0);
  sum_.h_gas = part(1);
  sum_.h_particle = part(2);
  sum_.bed_temperature = sums.back();
  count_ = count;
}

}  // namespace ember::coupling
