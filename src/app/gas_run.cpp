#include "app/gas_run.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/timer.hpp"
#include "io/vtk_mesh.hpp"

namespace ember::app {
namespace {

namespace fs = std::filesystem;

// Extras of a checkpoint (io/restart.hpp) under /gas and /tube.
const std::vector<double>& real_of(const io::RestartExtras& e, const std::string& name) {
  return e.real_values(name, "",
                       ": the checkpoint was written by a run without gas, or by another version");
}
std::int64_t integer_of(const io::RestartExtras& e, const std::string& name) {
  return e.integer_values(name, "", "", 1)[0];
}

// A JSON number, or null for NaN and infinities (which JSON has not).
std::string json_number(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "null"; }

const char* const residuals_header =
    "time,continuity_error,momentum_residual,pressure_residual,momentum_iterations,"
    "pressure_iterations";

// The probe angles' columns, then (unless `tube_columns` is false: probes.csv of a run before
// session 14, which a resume goes on writing as it was) the tube averages of the same sample,
// the values whose time averages are summary.json's tube figures.
std::string probes_header(bool tube_columns) {
  std::string h = "time,bed_temperature";
  for (const double a : probe_angles) {
    h += fmt::format(",solids_fraction_{0:g},h_gas_{0:g},h_particle_{0:g}", a);
  }
  if (tube_columns) h += ",solids_fraction_tube,h_gas_tube,h_particle_tube";
  return h;
}

}  // namespace

GasRun::GasRun(const CaseSetup& setup, dem::DemSolver& dem, const fs::path& output,
               double run_start_time, const io::RestartExtras* resume_from, double time)
    : setup_(setup),
      mesh_fingerprint_(mesh::mesh_fingerprint(setup.mesh)),
      output_(output),
      run_start_time_(run_start_time),
      solver_(setup.mesh, dem, *setup.gas, setup.coupling),
      snapshots_(output, "gas", "vtu", setup.config.output.gas_interval,
                 [this](const fs::path& file, double t) {
                   const auto& f = solver_.flow();
                   const auto& u = f.velocity();
                   std::vector<double> ux(u.size()), uy(u.size());
                   for (std::size_t c = 0; c < u.size(); ++c) {
                     ux[c] = u[c][0];
                     uy[c] = u[c][1];
                   }
                   const auto& turb = solver_.turbulence();
                   std::vector<io::CellField> fields{{"u_x", &ux},
                                                     {"u_y", &uy},
                                                     {"p", &f.pressure()},
                                                     {"alpha_f", &f.void_fraction()},
                                                     {"T", &solver_.gas_temperature()},
                                                     {"mu_t", &turb.turbulent_viscosity()}};
                   if (!turb.k().empty()) {
                     fields.push_back({"k", &turb.k()});
                     fields.push_back({"epsilon", &turb.epsilon()});
                   }
                   io::write_mesh_vtu(file, setup_.mesh, fields, t);
                 }),
      residuals_(resume_from
                     ? io::CsvSeries::resume(output / "gas_residuals.csv", residuals_header, time)
                     : io::CsvSeries(output / "gas_residuals.csv", residuals_header)) {
  const auto& c = setup.config;
  if (c.tube) {
    // Whole gas steps per block of the standard errors.
    const std::int64_t block =
        std::max<std::int64_t>(1, std::llround(c.tube->block_time / solver_.time_step()));
    tube_.emplace(solver_, c.tube->patch, c.tube->centre, static_cast<int>(c.tube->bins),
                  setup.tube_temperature, block);
  }
  if (resume_from) {
    const io::RestartExtras& e = *resume_from;
    // The gas state is stored by cell and by face: only the mesh it was saved on can take it.
    const std::int64_t saved =
        e.integer_values("gas/mesh_fingerprint", "",
                         ": the checkpoint was written by an ember that numbered a Gmsh mesh's "
                         "cells in an order that could change from run to run, so its gas state "
                         "cannot be matched to the cells; start the run again (from its packed "
                         "bed, restart.read)",
                         1)[0];
    if (saved != mesh_fingerprint_) {
      throw InputError(fmt::format(
          "dataset /gas/mesh_fingerprint is {:#x}, the case's mesh is {:#x}: the gas state was "
          "saved on another mesh (the mesh file or its parameters changed); resume with the "
          "case it was written with",
          static_cast<std::uint64_t>(saved), static_cast<std::uint64_t>(mesh_fingerprint_)));
    }
    coupling::GasState g;
    g.ux = real_of(e, "gas/ux");
    g.uy = real_of(e, "gas/uy");
    g.p = real_of(e, "gas/p");
    g.alpha = real_of(e, "gas/alpha");
    g.flux = real_of(e, "gas/flux");
    g.mu_eff = real_of(e, "gas/mu_eff");
    g.k = real_of(e, "gas/k");
    g.epsilon = real_of(e, "gas/epsilon");
    g.temperature = real_of(e, "gas/temperature");
    solver_.restore_gas_state(g);
    snapshots_.resume(time, static_cast<int>(integer_of(e, "gas/snapshot_count")),
                      real_of(e, "gas/next_snapshot_time").at(0));
    if (tube_) {
      tube_->restore(real_of(e, "tube/sums"), integer_of(e, "tube/samples"));
      // A checkpoint of an ember before the blocks (session 12): the samples so far are in no
      // block, so this run reports no standard error.
      if (e.real.contains("tube/blocks")) {
        tube_->blocks().restore(real_of(e, "tube/blocks"),
                                integer_of(e, "tube/samples_in_last_block"));
      } else if (tube_->samples() > 0) {
        tube_->blocks().forget();
      }
      next_probe_ = real_of(e, "tube/next_probe_time").at(0);
      const fs::path probes = output / "probes.csv";
      probes_tube_columns_ = io::CsvSeries::header_of(probes) != probes_header(false);
      probes_.emplace(io::CsvSeries::resume(probes, probes_header(probes_tube_columns_), time));
    }
  } else {
    if (tube_) {
      probes_.emplace(output / "probes.csv", probes_header(true));
      next_probe_ = time;
    }
    snapshots_.maybe_write(time, solver_.time_step());
  }
}

void GasRun::sample() {
  if (!tube_) return;
  const double t = solver_.time();
  last_ = tube_->sample(solver_);
  if (t - run_start_time_ >= setup_.config.tube->statistics_start - 0.5 * solver_.time_step()) {
    tube_->accumulate(*last_);
  }
  if (t + 0.5 * solver_.time_step() >= next_probe_) {
    std::string row = fmt::format("{:.9g},{:.6g}", t, last_->bed_temperature);
    for (const double a : probe_angles) {
      const auto b = static_cast<std::size_t>(tube_->bins().bin_of_angle(a));
      row += fmt::format(",{:.6g},{:.6g},{:.6g}", last_->solids_fraction[b], last_->h_gas[b],
                         last_->h_particle[b]);
    }
    if (probes_tube_columns_) {
      row += fmt::format(",{:.6g},{:.6g},{:.6g}", tube_->tube_average(last_->solids_fraction),
                         tube_->tube_average(last_->h_gas), tube_->tube_average(last_->h_particle));
    }
    probes_->append(row);
    const double every = setup_.config.tube->probes_interval;
    next_probe_ = next_due_time(t, solver_.time_step(), every);
  }
}

void GasRun::step() {
  solver_.step();
  const Stopwatch clock;
  // The log of every gas step: continuity error and residuals of its last SIMPLEC iteration.
  const cfd::FlowIterationReport& r = solver_.flow().last_report();
  residuals_.append(fmt::format("{:.9g},{:.3e},{:.3e},{:.3e},{},{}", solver_.time(),
                                r.continuity_error, r.momentum_residual, r.pressure_residual,
                                r.momentum_iterations, r.pressure_iterations));
  sample();
  snapshots_.maybe_write(solver_.time(), solver_.time_step());
  output_seconds_ += clock.seconds();
}

void GasRun::save(io::RestartExtras& e) const {
  const coupling::GasState g = solver_.gas_state();
  e.real["gas/ux"] = g.ux;
  e.real["gas/uy"] = g.uy;
  e.real["gas/p"] = g.p;
  e.real["gas/alpha"] = g.alpha;
  e.real["gas/flux"] = g.flux;
  e.real["gas/mu_eff"] = g.mu_eff;
  e.real["gas/k"] = g.k;
  e.real["gas/epsilon"] = g.epsilon;
  e.real["gas/temperature"] = g.temperature;
  e.integer["gas/mesh_fingerprint"] = {mesh_fingerprint_};
  e.integer["gas/snapshot_count"] = {snapshots_.count()};
  e.real["gas/next_snapshot_time"] = {snapshots_.next()};
  if (tube_) {
    e.real["tube/sums"] = tube_->sums();
    e.integer["tube/samples"] = {tube_->samples()};
    e.real["tube/blocks"] = tube_->blocks().state();
    e.integer["tube/samples_in_last_block"] = {tube_->blocks().partial_count()};
    e.real["tube/next_probe_time"] = {next_probe_};
  }
}

void GasRun::write_profile() const {
  if (!tube_) return;
  const coupling::TubeSample m = tube_->mean();
  const auto& c = setup_.config;
  write_file_atomically(output_ / "tube_profile.csv", [&](std::ostream& o) {
    o << fmt::format(
        "# time averages over {} gas steps from run-phase time {:g} s; T_wall {:g} K, mean T_bed "
        "{:.6g} K; angle clockwise from the top of the tube [deg]\n",
        tube_->samples(), c.tube->statistics_start, tube_->wall_temperature(), m.bed_temperature);
    o << "angle,solids_fraction,h_gas,h_particle\n";
    for (int b = 0; b < tube_->bins().bins(); ++b) {
      const auto k = static_cast<std::size_t>(b);
      o << fmt::format("{:g},{:.6g},{:.6g},{:.6g}\n", tube_->bins().bin_centre(b),
                       m.solids_fraction[k], m.h_gas[k], m.h_particle[k]);
    }
  });
}

void GasRun::finish() {
  if (snapshots_.enabled()) snapshots_.write(solver_.time());
  write_profile();
}

std::string GasRun::summary_json() const {
  const auto& s = solver_.seconds();
  const auto& b = solver_.balance();
  std::string out = fmt::format(
      "  \"gas_time_step\": {:.9g},\n  \"gas_cells\": {},\n"
      "  \"gas_steps_with_exchange_ahead\": {},\n"
      "  \"seconds\": {{\"dem\": {:.6g}, \"locate_and_void_fraction\": {:.6g}, \"exchange\": "
      "{:.6g}, \"gas_sources\": {:.6g}, \"gas\": {:.6g}, \"energy_beside_turbulence\": "
      "{:.6g}, \"dem_and_gas\": {:.6g}, \"step\": {:.6g}, "
      "\"tube_statistics_and_gas_output\": {:.6g}}},\n"
      "  \"last_exchange\": {{\"force_on_particles\": [{:.9g}, {:.9g}], \"force_on_gas\": "
      "[{:.9g}, {:.9g}], \"heat_to_particles\": {:.9g}, \"heat_to_gas\": {:.9g}}}",
      solver_.time_step(), setup_.mesh.n_cells(), s.exchanges_ahead, s.dem,
      s.locate_and_void_fraction, s.exchange, s.gas_sources, s.gas, s.energy_beside_turbulence,
      s.dem_and_gas, s.step, output_seconds_, b.force_on_particles[0], b.force_on_particles[1],
      b.force_on_gas[0], b.force_on_gas[1], b.heat_to_particles, b.heat_to_gas);
  if (tube_) {
    const coupling::TubeSample m = tube_->mean();
    const auto& t = *setup_.config.tube;
    // Batch means (core/batch_means.hpp): null below two blocks.
    const auto se = tube_->blocks().standard_error();
    out += fmt::format(
        ",\n  \"tube\": {{\n    \"statistics_start\": {:g},\n    \"statistics_end\": {:.9g},\n"
        "    \"samples\": {},\n    \"wall_temperature\": {:g},\n    \"bed_temperature\": {:.6g},\n"
        "    \"solids_fraction\": {:.6g},\n    \"h_gas\": {:.6g},\n    \"h_particle\": {:.6g},\n"
        "    \"block_time\": {:g},\n    \"blocks\": {},\n    \"standard_error\": "
        "{{\"solids_fraction\": {}, \"h_gas\": {}, \"h_particle\": {}}}\n  }}",
        t.statistics_start, solver_.time() - run_start_time_, tube_->samples(),
        tube_->wall_temperature(), m.bed_temperature, tube_->tube_average(m.solids_fraction),
        tube_->tube_average(m.h_gas), tube_->tube_average(m.h_particle), t.block_time,
        tube_->blocks().blocks(), json_number(se[0]), json_number(se[1]), json_number(se[2]));
  }
  return out;
}

std::string GasRun::log_line() const {
  const auto& s = solver_.seconds();
  const auto& r = solver_.flow().last_report();
  double max_speed = 0;
  for (const auto& u : solver_.flow().velocity()) max_speed = std::max(max_speed, norm(u));
  std::string line = fmt::format(
      "gas: largest speed {:.3g} m/s, continuity error {:.2e}, momentum residual {:.2e}, "
      "pressure iterations {}, heat exchange number {:.3g}; wall seconds dem {:.1f}, void "
      "fraction {:.1f}, exchange {:.1f}, gas {:.1f}, dem and gas {:.1f}",
      max_speed, solver_.flow().continuity_error(), r.momentum_residual, r.pressure_iterations,
      solver_.heat_exchange_number(), s.dem, s.locate_and_void_fraction, s.exchange, s.gas,
      s.dem_and_gas);
  if (last_) {
    line += fmt::format("; tube: T_bed {:.2f} K, h_gas {:.4g}, h_particle {:.4g} W/m2/K",
                        last_->bed_temperature, tube_->tube_average(last_->h_gas),
                        tube_->tube_average(last_->h_particle));
  }
  return line;
}

}  // namespace ember::app
