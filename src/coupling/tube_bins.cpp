#include "coupling/tube_bins.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace ember::coupling {

TubeBins::TubeBins(const mesh::Mesh& mesh, const std::string& patch, const Vec2& centre,
                   double depth, int bins)
    : mesh_(mesh), centre_(centre), depth_(depth), bins_(bins) {
  if (bins < 1) throw Error("tube bins: at least one bin");
  const mesh::Patch& tube = mesh.patch(patch);
  first_face_ = tube.start;
  face_count_ = tube.size;
  area_.assign(static_cast<std::size_t>(bins), 0.0);
  for (int f = tube.start; f < tube.end(); ++f) {
    const Vec3& c = mesh.face_centres[static_cast<std::size_t>(f)];
    const int b = bin_of({{c[0], c[1]}});
    face_bin_.push_back(b);
    area_[static_cast<std::size_t>(b)] += mesh.face_areas[static_cast<std::size_t>(f)] * depth;
  }
}

double TubeBins::angle_of(const Vec2& p) const {
  // atan2(dx, dy): 0 straight up, +90 degrees towards +x: clockwise from the top.
  double a = std::atan2(p[0] - centre_[0], p[1] - centre_[1]) * 180.0 / std::numbers::pi;
  if (a < 0) a += 360.0;
  return a >= 360.0 ? 0.0 : a;
}

int TubeBins::bin_of_angle(double degrees) const {
  return std::min(bins_ - 1, static_cast<int>(degrees / (360.0 / bins_)));
}

std::vector<double> TubeBins::particle_tube_h(const dem::WallSet& walls, unsigned tube_wall,
                                              const std::vector<double>& feature_heat_rate,
                                              double wall_temperature,
                                              double bed_temperature) const {
  std::vector<double> heat(static_cast<std::size_t>(bins_), 0.0);
  const std::size_t ns = walls.segments.size();
  for (std::size_t f = 0; f < feature_heat_rate.size(); ++f) {
    if (feature_heat_rate[f] == 0 ||
        walls.feature_wall(static_cast<std::uint32_t>(f)) != tube_wall) {
      continue;
    }
    Vec2 at;
    if (f < ns) {
      at = 0.5 * (walls.vertices[walls.segments[f][0]] + walls.vertices[walls.segments[f][1]]);
    } else {
      at = walls.vertices[f - ns];
    }
    heat[static_cast<std::size_t>(bin_of(at))] += feature_heat_rate[f];
  }
  const double dt = wall_temperature - bed_temperature;
  for (std::size_t b = 0; b < heat.size(); ++b) heat[b] /= area_[b] * dt;  // Eq. 35
  return heat;
}

std::vector<double> TubeBins::gas_tube_h(const std::vector<double>& wall_heat_flux,
                                         double wall_temperature, double bed_temperature) const {
  std::vector<double> heat(static_cast<std::size_t>(bins_), 0.0);
  const int ni = mesh_.n_internal_faces();
  for (int k = 0; k < face_count_; ++k) {
    const auto b = static_cast<std::size_t>(face_bin_[static_cast<std::size_t>(k)]);
    heat[b] += wall_heat_flux.at(static_cast<std::size_t>(first_face_ + k - ni));
  }
  const double dt = wall_temperature - bed_temperature;
  // Per m depth over the length: area / depth.
  for (std::size_t b = 0; b < heat.size(); ++b) heat[b] /= area_[b] / depth_ * dt;  // Eq. 34
  return heat;
}

double bed_gas_temperature(const mesh::Mesh& mesh, const std::vector<double>& void_fraction,
                           const std::vector<double>& gas_temperature, double solids_threshold) {
  double sum = 0, weight = 0, sum_all = 0, weight_all = 0;
  for (std::size_t c = 0; c < void_fraction.size(); ++c) {
    const double w = void_fraction[c] * mesh.cell_volumes[c];
    sum_all += w * gas_temperature[c];
    weight_all += w;
    if (1.0 - void_fraction[c] >= solids_threshold) {
      sum += w * gas_temperature[c];
      weight += w;
    }
  }
  return weight > 0 ? sum / weight : sum_all / weight_all;
}

std::vector<double> TubeBins::solids_fraction(const std::vector<double>& void_fraction) const {
  std::vector<double> sum(static_cast<std::size_t>(bins_), 0.0), length(sum.size(), 0.0);
  for (int k = 0; k < face_count_; ++k) {
    const auto f = static_cast<std::size_t>(first_face_ + k);
    const auto b = static_cast<std::size_t>(face_bin_[static_cast<std::size_t>(k)]);
    const double w = mesh_.face_areas[f];
    sum[b] += w * (1.0 - void_fraction[static_cast<std::size_t>(mesh_.owner[f])]);
    length[b] += w;
  }
  for (std::size_t b = 0; b < sum.size(); ++b) sum[b] = length[b] > 0 ? sum[b] / length[b] : 0.0;
  return sum;
}

}  // namespace ember::coupling
