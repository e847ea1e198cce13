#include "app/run_case.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <memory>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/timer.hpp"
#include "io/contact_history.hpp"
#include "io/pvd_series.hpp"
#include "io/restart.hpp"
#include "io/segments_csv.hpp"
#include "io/vtk_particles.hpp"

namespace ember::app {
namespace {

namespace fs = std::filesystem;

void prepare_output_folder(const RunOptions& o) {
  if (fs::exists(o.output / "run.log") && !o.overwrite) {
    throw InputError(fmt::format(
        "output folder '{}' holds an earlier run (run.log); pass --overwrite to replace it, or "
        "choose another folder with -o",
        o.output.string()));
  }
  std::error_code ec;
  fs::create_directories(o.output / "particles", ec);
  if (ec) {
    throw InputError(
        fmt::format("cannot create output folder '{}': {}", o.output.string(), ec.message()));
  }
}

std::shared_ptr<spdlog::logger> make_logger(const fs::path& folder) {
  auto console = std::make_shared<spdlog::sinks::stdout_color_sink_mt>();
  auto file =
      std::make_shared<spdlog::sinks::basic_file_sink_mt>((folder / "run.log").string(), true);
  auto log = std::make_shared<spdlog::logger>("ember", spdlog::sinks_init_list{console, file});
  log->set_pattern("[%H:%M:%S] %v");
  log->flush_on(spdlog::level::info);
  return log;
}

// Particle snapshots on the case's schedule, listed in particles.pvd as they complete.
class SnapshotWriter {
 public:
  SnapshotWriter(const fs::path& folder, double interval)
      : folder_(folder), interval_(interval), series_(folder / "particles.pvd") {}

  void maybe_write(const dem::DemSolver& s) {
    if (interval_ <= 0 || s.time() + 0.5 * s.settings().time_step < next_) return;
    write(s);
    next_ = (std::floor(s.time() / interval_ + 1e-9) + 1) * interval_;
  }
  void write(const dem::DemSolver& s) {
    const fs::path rel = fs::path("particles") / fmt::format("particles_{:06d}.vtp", count_++);
    io::write_particles_vtp(folder_ / rel, s.particles(), s.time());
    series_.add(s.time(), rel);
  }
  [[nodiscard]] int count() const { return count_; }

 private:
  fs::path folder_;
  double interval_;
  double next_ = 0;
  int count_ = 0;
  io::PvdSeries series_;
};

}  // namespace

int run_case(const CaseSetup& setup, const RunOptions& options) {
  const auto& c = setup.config;
  prepare_output_folder(options);
  auto log = make_logger(options.output);
  log->info("ember run {} -> {} ({} threads)", c.file.string(), options.output.string(),
            omp_get_max_threads());
  log->info("resolved case:\n{}", config::resolved_yaml(c));
  log->info("mesh {}: {} cells, {} wall segments", c.mesh.file.string(), setup.mesh.n_cells(),
            setup.walls.segments.size());

  std::vector<std::array<Vec2, 2>> segs;
  std::vector<std::string> names;
  for (std::size_t k = 0; k < setup.walls.segments.size(); ++k) {
    const auto& s = setup.walls.segments[k];
    segs.push_back({setup.walls.vertices[s[0]], setup.walls.vertices[s[1]]});
    names.push_back(setup.walls.walls[setup.walls.segment_wall[k]].name);
  }
  io::write_segments_csv(options.output / "walls.csv", segs, names);

  Stopwatch wall_clock;
  InitialState state = initial_state(setup);
  log->info("{} particles {}", state.particles.size(),
            c.fill ? "inserted at random" : "read from " + c.restart.read.string());
  dem::DemSolver solver = make_solver(setup, std::move(state));
  SnapshotWriter snapshots(options.output, c.output.particles_interval);
  snapshots.maybe_write(solver);

  double settle_time = 0, settle_energy = 0;
  if (c.fill) {
    double last_log = -1;
    const auto result = dem::settle(
        solver, c.fill->settle_kinetic_energy, c.fill->max_time, 100,
        [&](const dem::SettleResult& r) {
          snapshots.maybe_write(solver);
          if (r.time - last_log >= 0.05) {
            log->info("settling: t = {:.3f} s, mean kinetic energy {:.3e} J per particle", r.time,
                      r.mean_kinetic_energy);
            last_log = r.time;
          }
        });
    if (!result.settled) {
      throw RunError(fmt::format(
          "fill: the bed did not settle within fill.max_time = {} s: mean kinetic energy "
          "{:.3e} J per particle is above fill.settle_kinetic_energy = {:.3e} J; raise "
          "fill.max_time or the threshold",
          c.fill->max_time, result.mean_kinetic_energy, c.fill->settle_kinetic_energy));
    }
    settle_time = result.time;
    settle_energy = result.mean_kinetic_energy;
    log->info("settled after {:.3f} s ({} steps): mean kinetic energy {:.3e} J per particle",
              result.time, result.steps, result.mean_kinetic_energy);
  }
  if (!c.restart.write.empty()) {
    io::RestartInfo info{solver.time(), solver.step_count(), c.name, config::resolved_yaml(c)};
    io::write_restart(options.output / c.restart.write, solver.particles(), info,
                      io::resume_extras(solver));
    log->info("packed bed written to {}", (options.output / c.restart.write).string());
  }

  const auto steps = static_cast<std::int64_t>(std::llround(c.run.end_time / c.dem.time_step));
  const std::int64_t log_every = std::max<std::int64_t>(1, steps / 20);
  Stopwatch run_clock;
  for (std::int64_t k = 1; k <= steps; ++k) {
    solver.step();
    snapshots.maybe_write(solver);
    if (k % log_every == 0) {
      log->info("t = {:.4f} s ({:.0f}%), {} contacts, {} wall contacts", solver.time(),
                100.0 * static_cast<double>(k) / static_cast<double>(steps),
                solver.statistics().particle_contacts, solver.statistics().wall_contacts);
    }
  }
  const double run_seconds = run_clock.seconds();
  snapshots.write(solver);

  const double n = static_cast<double>(solver.particles().size());
  const double total_steps = static_cast<double>(solver.step_count());
  const double rate = steps > 0 ? n * static_cast<double>(steps) / run_seconds : 0.0;
  std::string walls_json;
  for (std::size_t w = 0; w < setup.walls.walls.size(); ++w) {
    walls_json += fmt::format("{}    \"{}\": {:.9g}", w ? ",\n" : "", setup.walls.walls[w].name,
                              solver.wall_heat_rate(w));
  }
  write_file_atomically(options.output / "summary.json", [&](std::ostream& out) {
    out << fmt::format(
        "{{\n  \"case\": \"{}\",\n  \"particles\": {},\n  \"time\": {:.9g},\n  \"dem_steps\": {},\n"
        "  \"settle_time\": {:.9g},\n  \"settle_mean_kinetic_energy\": {:.9g},\n"
        "  \"wall_seconds\": {:.6g},\n  \"threads\": {},\n"
        "  \"particle_steps_per_second\": {:.6g},\n  \"neighbour_rebuilds\": {},\n"
        "  \"wall_heat_rate_into_particles_W\": {{\n{}\n  }}\n}}\n",
        c.name, solver.particles().size(), solver.time(), solver.step_count(), settle_time,
        settle_energy, wall_clock.seconds(), omp_get_max_threads(), rate,
        solver.statistics().rebuilds, walls_json);
  });
  log->info(
      "done: t = {:.4f} s, {} steps in {:.1f} s; {:.3g} particle-steps/s over the run "
      "phase; {} snapshots",
      solver.time(), total_steps, wall_clock.seconds(), rate, snapshots.count());
  return 0;
}

}  // namespace ember::app
