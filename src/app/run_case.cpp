#include "app/run_case.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>

#include "app/gas_run.hpp"
#include "app/run_control.hpp"
#include "app/snapshot_series.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/timer.hpp"
#include "io/checkpoint.hpp"
#include "io/contact_history.hpp"
#include "io/pvd_series.hpp"
#include "io/restart.hpp"
#include "io/segments_csv.hpp"
#include "io/vtk_particles.hpp"

namespace ember::app {
namespace {

namespace fs = std::filesystem;

// Steps between the checks of the particles (speed, finite values, inside the domain).
constexpr std::int64_t health_every = 100;
// Steps between copies of the last good state kept in memory (written if the run fails).
constexpr std::int64_t good_state_every = 500;
// Steps between looks for the control files.
constexpr std::int64_t control_files_every = 200;

void prepare_output_folder(const RunOptions& o, bool resuming) {
  if (!resuming && fs::exists(o.output / "run.log") && !o.overwrite) {
    throw InputError(fmt::format(
        "output folder '{}' holds an earlier run (run.log); pass --overwrite to replace it, "
        "`ember resume {}` to go on from its newest checkpoint, or choose another folder with -o",
        o.output.string(), o.output.string()));
  }
  std::error_code ec;
  fs::create_directories(o.output / "particles", ec);
  if (ec) {
    throw InputError(
        fmt::format("cannot create output folder '{}': {}", o.output.string(), ec.message()));
  }
  if (!resuming) {
    // A new run: an earlier run's checkpoints would be taken for this one's by `ember resume`.
    for (const fs::path& p : io::list_checkpoints(o.output)) fs::remove(p, ec);
  }
}

std::shared_ptr<spdlog::logger> make_logger(const fs::path& folder, bool append) {
  auto console = std::make_shared<spdlog::sinks::stdout_color_sink_mt>();
  auto file =
      std::make_shared<spdlog::sinks::basic_file_sink_mt>((folder / "run.log").string(), !append);
  auto log = std::make_shared<spdlog::logger>("ember", spdlog::sinks_init_list{console, file});
  log->set_pattern("[%H:%M:%S] %v");
  log->flush_on(spdlog::level::info);
  return log;
}

// A stop request while the bed is being filled, after its checkpoint.
struct StopWhileFilling {};

// The checkpoint's case against this one; the lines of keys added to ember since it was
// written (they take their defaults), for the log.
std::vector<std::string> check_checkpoint_matches(const io::CheckpointData& ck,
                                                  const config::CaseConfig& c,
                                                  const fs::path& file) {
  if (ck.restart.info.case_name != c.name) {
    throw InputError(fmt::format(
        "{}: checkpoint of case '{}', not of case '{}' ({}); resume a checkpoint with the case "
        "that wrote it",
        file.string(), ck.restart.info.case_name, c.name, c.file.string()));
  }
  const config::ResolvedCaseComparison same =
      config::compare_resolved(ck.restart.info.case_text, config::resolved_yaml(c));
  if (same.mismatch) {
    throw InputError(fmt::format(
        "{}: checkpoint written from another version of case '{}' ({}): {}; a resumed run "
        "must use the case that wrote the checkpoint (start a new run to change it)",
        file.string(), c.name, c.file.string(), *same.mismatch));
  }
  return same.added;
}

// What is wrong with the particles, or nothing: a non-finite or too fast velocity, or a
// position outside the mesh's box (with a diameter and the walls' oscillation amplitude of
// margin).
std::optional<std::string> particle_problem(const dem::DemSolver& s, const mesh::BoundingBox& box,
                                            double max_speed) {
  const auto& p = s.particles();
  double wall_travel = 0;  // oscillating walls may carry particles past the mesh's box
  for (const auto& w : s.walls().walls)
    wall_travel = std::max(wall_travel, norm(w.oscillation_amplitude));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double vx = p.v[0][i], vy = p.v[1][i], x = p.x[0][i], y = p.x[1][i];
    if (!std::isfinite(vx) || !std::isfinite(vy) || !std::isfinite(p.omega[i]) ||
        !std::isfinite(x) || !std::isfinite(y)) {
      return fmt::format(
          "particle {} has a non-finite state at t = {:.6g} s (step {}): position ({:.6g}, "
          "{:.6g}) m, velocity ({:.6g}, {:.6g}) m/s; likely causes: a time step too large for "
          "the contact stiffness, or a damaged initial state",
          p.id[i], s.time(), s.step_count(), x, y, vx, vy);
    }
    const double speed = std::hypot(vx, vy);
    if (speed > max_speed) {
      return fmt::format(
          "particle {} moves at {:.6g} m/s at t = {:.6g} s (step {}), above run.max_speed = {:g} "
          "m/s: position ({:.6g}, {:.6g}) m, velocity ({:.6g}, {:.6g}) m/s; likely causes: "
          "overlaps too deep for the stiffness (a time step too large, particles placed "
          "overlapping), a wall moving too fast, or a limit too low for the case",
          p.id[i], speed, s.time(), s.step_count(), max_speed, x, y, vx, vy);
    }
    const double margin = 2 * p.radius[i] + wall_travel;
    if (x < box.min[0] - margin || x > box.max[0] + margin || y < box.min[1] - margin ||
        y > box.max[1] + margin) {
      return fmt::format(
          "particle {} left the domain at t = {:.6g} s (step {}): position ({:.6g}, {:.6g}) m, "
          "velocity ({:.6g}, {:.6g}) m/s, outside the mesh [{:g}, {:g}] x [{:g}, {:g}] m; likely "
          "causes: a gap in the walls (a boundary patch not listed under walls:), or a time step "
          "too large for the stiffness",
          p.id[i], s.time(), s.step_count(), x, y, vx, vy, box.min[0], box.max[0], box.min[1],
          box.max[1]);
    }
  }
  return std::nullopt;
}

// What is wrong with the gas, or nothing: a non-finite velocity, pressure or temperature.
std::optional<std::string> gas_problem(const coupling::CoupledSolver& s) {
  const auto& u = s.flow().velocity();
  const auto& p = s.flow().pressure();
  const auto& t = s.gas_temperature();
  const mesh::Mesh& m = s.flow().mesh();
  for (std::size_t c = 0; c < u.size(); ++c) {
    if (!std::isfinite(u[c][0]) || !std::isfinite(u[c][1]) || !std::isfinite(p[c]) ||
        !std::isfinite(t[c])) {
      return fmt::format(
          "the gas has a non-finite state in cell {} at ({:.6g}, {:.6g}) m, t = {:.6g} s (step "
          "{}): velocity ({:.6g}, {:.6g}) m/s, pressure {:.6g} Pa, temperature {:.6g} K; likely "
          "causes: a gas step too large for the mesh, drag too stiff for the step "
          "(coupling.dem_steps), or a boundary condition that lets mass in without an outlet",
          c, m.cell_centres[c][0], m.cell_centres[c][1], s.time(), s.dem().step_count(), u[c][0],
          u[c][1], p[c], t[c]);
    }
  }
  return std::nullopt;
}

// A state of the run, complete enough to be written as a checkpoint later.
struct SavedState {
  dem::ParticleStore2 particles;
  io::RestartInfo info;
  io::RestartExtras extras;
  io::CheckpointState state;
};

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--:--";
  const long long s = std::llround(seconds);
  return fmt::format("{}:{:02d}:{:02d}", s / 3600, (s / 60) % 60, s % 60);
}

}  // namespace

fs::path newest_checkpoint(const fs::path& folder) {
  if (!fs::is_directory(folder)) {
    throw InputError(fmt::format("'{}' is not a folder of an ember run", folder.string()));
  }
  const auto all = io::list_checkpoints(folder);
  if (all.empty()) {
    throw InputError(
        fmt::format("'{}' holds no checkpoint (checkpoint_<step>.h5): nothing to resume; set "
                    "checkpoint.interval in the case, or stop runs with SIGINT or a 'stop' file",
                    folder.string()));
  }
  return all.back();
}

fs::path case_of_checkpoint(const fs::path& checkpoint, const fs::path& folder) {
  const io::RestartData r = io::read_restart(checkpoint);
  fs::path file = folder / "resumed_case.yaml";
  write_file_atomically(file, [&](std::ostream& out) { out << r.info.case_text; });
  return file;
}

int run_case(const CaseSetup& setup, const RunOptions& options) {
  const auto& c = setup.config;
  const bool resuming = !options.restart.empty();
  std::optional<io::CheckpointData> ck;
  std::vector<std::string> added_keys;
  if (resuming) {
    ck = io::read_checkpoint(options.restart);
    added_keys = check_checkpoint_matches(*ck, c, options.restart);
  }
  // A checkpoint written while filling resumes the fill; any other, the run phase.
  const bool resume_fill = resuming && ck->state.filling;
  const bool resume_run = resuming && !resume_fill;
  prepare_output_folder(options, resuming);
  const fs::path& out = options.output;
  auto log = make_logger(out, resuming);
  log->info("ember run {} -> {} ({} threads)", c.file.string(), out.string(),
            omp_get_max_threads());
  log->info("resolved case:\n{}", config::resolved_yaml(c));
  for (const std::string& line : added_keys) {
    log->info("the checkpoint's case predates key '{}' of this ember: its default is used",
              line.substr(line.find_first_not_of(' ')));
  }
  log->info("mesh {}: {} cells, {} wall segments", c.mesh.file.string(), setup.mesh.n_cells(),
            setup.walls.segments.size());

  std::vector<std::array<Vec2, 2>> segs;
  std::vector<std::string> names;
  for (std::size_t k = 0; k < setup.walls.segments.size(); ++k) {
    const auto& s = setup.walls.segments[k];
    segs.push_back({setup.walls.vertices[s[0]], setup.walls.vertices[s[1]]});
    names.push_back(setup.walls.walls[setup.walls.segment_wall[k]].name);
  }
  io::write_segments_csv(out / "walls.csv", segs, names);

  RunControl control(out);
  Stopwatch wall_clock;
  const double dt = c.dem.time_step;
  io::CheckpointState state;
  std::optional<dem::DemSolver> solver_slot;
  std::optional<SnapshotSeries> snapshot_slot;
  const auto particle_snapshots = [&](const dem::DemSolver& s) {
    return SnapshotSeries(
        out, "particles", "vtp", c.output.particles_interval,
        [&s](const fs::path& file, double t) { io::write_particles_vtp(file, s.particles(), t); });
  };

  if (resuming) {
    io::RestartData& r = ck->restart;
    auto histories = io::resume_state_from(r.extras, r.particles, options.restart.string());
    InitialState init;
    init.particles = std::move(r.particles);
    init.time = r.info.time;
    init.histories = std::move(histories);
    solver_slot.emplace(make_solver(setup, std::move(init)));
    solver_slot->set_step_count(r.info.step);
    state = ck->state;
    snapshot_slot.emplace(particle_snapshots(*solver_slot));
    snapshot_slot->resume(r.info.time, static_cast<int>(state.snapshot_count),
                          state.next_snapshot_time);
    // Checkpoints after the one resumed from belong to a future this run replaces.
    for (const fs::path& p : io::list_checkpoints(out)) {
      if (io::checkpoint_step(p) > r.info.step) {
        log->info("removing {}: it comes after the checkpoint resumed from", p.string());
        fs::remove(p);
      }
    }
    if (resume_fill) {
      log->info("resumed from {}: t = {:.6g} s, step {}, filling (settling for {:.6g} s)",
                options.restart.string(), r.info.time, r.info.step, state.settle_time);
    } else {
      log->info("resumed from {}: t = {:.6g} s, step {}, run phase at {:.6g} s of {:g} s",
                options.restart.string(), r.info.time, r.info.step,
                static_cast<double>(state.run_step) * dt, c.run.end_time);
    }
  } else {
    InitialState init = initial_state(setup);
    log->info("{} particles {}", init.particles.size(),
              c.fill ? "inserted at random" : "read from " + c.restart.read.string());
    solver_slot.emplace(make_solver(setup, std::move(init)));
    snapshot_slot.emplace(particle_snapshots(*solver_slot));
    snapshot_slot->maybe_write(solver_slot->time(), dt);
  }
  dem::DemSolver& solver = *solver_slot;
  SnapshotSeries& snapshots = *snapshot_slot;

  // The run phase, resumable from any checkpoint. With gas, the loop takes gas steps of n DEM
  // steps; every count below is in DEM steps and a multiple of n.
  const std::string case_text = config::resolved_yaml(c);
  const std::int64_t n = c.gas ? c.coupling.dem_steps : 1;
  const auto whole = [&](double seconds) {
    return n * static_cast<std::int64_t>(std::llround(seconds / (dt * static_cast<double>(n))));
  };
  const std::int64_t steps = whole(c.run.end_time);
  const std::int64_t until_step =
      options.until >= 0 ? std::min(steps, whole(options.until)) : steps;
  const std::int64_t checkpoint_every =
      c.checkpoint.interval > 0 ? std::max(n, whole(c.checkpoint.interval)) : 0;
  const std::int64_t log_every = std::max(n, whole(c.run.end_time / 20));
  // Whether step k, taken in strides of `stride` steps, is the first at or after a multiple of
  // `every`.
  const auto crossed = [](std::int64_t k, std::int64_t every, std::int64_t stride) {
    return every > 0 && k / every != (k - stride) / every;
  };
  const auto reached = [&](std::int64_t k, std::int64_t every) { return crossed(k, every, n); };
  const mesh::BoundingBox& box = setup.mesh.bounding_box();
  std::optional<GasRun> gas;
  const auto capture = [&]() {
    state.snapshot_count = snapshots.count();
    state.next_snapshot_time = snapshots.next();
    SavedState saved{solver.particles(),
                     {solver.time(), solver.step_count(), c.name, case_text},
                     io::resume_extras(solver),
                     state};
    if (gas) gas->save(saved.extras);
    return saved;
  };
  std::int64_t last_checkpoint_step = resuming ? solver.step_count() : -1;
  const auto save = [&](const SavedState& s) {
    fs::path path = io::checkpoint_path(out, s.info.step);
    io::write_checkpoint(path, s.particles, s.info, s.extras, s.state);
    io::prune_checkpoints(out, c.checkpoint.keep);
    last_checkpoint_step = s.info.step;
    return path;
  };
  if (c.fill && !resume_run) {
    double last_log = -1;
    dem::SettleResult result;
    std::optional<dem::SettleResult> so_far;
    if (resume_fill) {
      so_far = dem::SettleResult{false,
                                 state.settle_time,
                                 state.settle_mean_kinetic_energy,
                                 state.settle_steps,
                                 state.settle_start_time,
                                 state.settle_peak_kinetic_energy};
    }
    constexpr std::int64_t settle_check_every = 100;
    try {
      result = dem::settle(
          solver, c.fill->settle_kinetic_energy, c.fill->max_time, settle_check_every,
          [&](const dem::SettleResult& r) {
            snapshots.maybe_write(solver.time(), dt);
            const Request q = control.poll(true);
            const std::int64_t k = solver.step_count();
            const bool scheduled = crossed(k, checkpoint_every, settle_check_every);
            if (q != Request::none || scheduled) {
              // A checkpoint of the fill: resumed, the settling goes on from this check.
              state.filling = true;
              state.settle_time = r.time;
              state.settle_mean_kinetic_energy = r.mean_kinetic_energy;
              state.settle_steps = r.steps;
              state.settle_start_time = r.start_time;
              state.settle_peak_kinetic_energy = r.peak_kinetic_energy;
              const fs::path path = save(capture());
              state.filling = false;
              solver.particles_changed();  // as a run resumed from it rebuilds its lists
              if (q != Request::none) {
                log->info("{} while filling: checkpoint {} at t = {:.6g} s (step {})",
                          q == Request::stop ? "stop requested" : "save-state requested",
                          path.string(), solver.time(), k);
              }
              if (q == Request::stop) throw StopWhileFilling{};
            }
            if (r.time - last_log >= 0.05) {
              log->info("settling: t = {:.3f} s, mean kinetic energy {:.3e} J per particle", r.time,
                        r.mean_kinetic_energy);
              last_log = r.time;
            }
          },
          so_far ? &*so_far : nullptr);
    } catch (const StopWhileFilling&) {
      log->info(
          "stopped while filling at t = {:.6g} s (step {}); go on with `ember resume {}` (exit "
          "code {})",
          solver.time(), solver.step_count(), out.string(), exit_stopped);
      return exit_stopped;
    }
    if (!result.settled) {
      throw RunError(fmt::format(
          "fill: the bed did not settle within fill.max_time = {} s: mean kinetic energy "
          "{:.3e} J per particle is above fill.settle_kinetic_energy = {:.3e} J; raise "
          "fill.max_time or the threshold",
          c.fill->max_time, result.mean_kinetic_energy, c.fill->settle_kinetic_energy));
    }
    state.settle_time = result.time;
    state.settle_mean_kinetic_energy = result.mean_kinetic_energy;
    log->info("settled after {:.3f} s ({} steps): mean kinetic energy {:.3e} J per particle",
              result.time, result.steps, result.mean_kinetic_energy);
  }
  if (!c.restart.write.empty() && !resume_run) {
    io::RestartInfo info{solver.time(), solver.step_count(), c.name, config::resolved_yaml(c)};
    io::write_restart(out / c.restart.write, solver.particles(), info, io::resume_extras(solver));
    log->info("packed bed written to {}", (out / c.restart.write).string());
  }
  if (!resume_run) state.run_start_time = solver.time();

  if (c.gas) {
    try {
      gas.emplace(setup, solver, out, state.run_start_time,
                  resume_run ? &ck->restart.extras : nullptr, solver.time());
    } catch (const InputError& e) {
      if (!resuming) throw;
      throw InputError(fmt::format("{}: {}", options.restart.string(), e.what()));
    }
    log->info("gas: {} cells, step {:g} s ({} DEM steps), {} outer iterations, turbulence {}",
              setup.mesh.n_cells(), gas->solver().time_step(), n, c.gas->outer_iterations,
              c.gas->turbulence);
  }
  if (resume_run && state.run_step >= until_step) {
    throw InputError(fmt::format(
        "{}: the checkpoint is at {:.6g} s of the run phase, {}: nothing to resume",
        options.restart.string(), static_cast<double>(state.run_step) * dt,
        until_step == steps ? fmt::format("the end (run.end_time = {:g} s)", c.run.end_time)
                            : fmt::format("past --until {:g} s", options.until)));
  }

  // A failed run: its last good state becomes the newest checkpoint, and the message says so.
  std::optional<SavedState> last_good;
  const auto fail = [&](const std::string& what) {
    std::string where;
    // Into run.log only: the command line prints the message on stderr.
    log->sinks().front()->set_level(spdlog::level::off);
    if (last_good) {
      fs::path path;
      try {
        path = last_good->info.step > last_checkpoint_step
                   ? save(*last_good)
                   : io::checkpoint_path(out, last_checkpoint_step);
      } catch (const std::exception& e) {
        const std::string why = e.what();
        log->error("run failed: {}; the last good state could not be written: {}", what, why);
        throw RunError(what + "; the last good state could not be written: " + why);
      }
      where = fmt::format(
          "; the last good state (t = {:.6g} s, step {}) is in {}, to inspect or to resume with "
          "changed settings in a new run",
          last_good->info.time, last_good->info.step, path.string());
    }
    log->error("run failed: {}{}", what, where);
    throw RunError(what + where);
  };

  const bool on_terminal = ::isatty(STDERR_FILENO) == 1;
  const double progress_every = on_terminal ? 0.5 : 10.0;  // wall seconds
  double last_progress = 0;
  const std::int64_t first_step = state.run_step;
  double output_seconds = 0;  // particle snapshots and checkpoints of the run phase [s]
  Stopwatch run_clock;
  const auto progress = [&](std::int64_t k) {
    const double now = run_clock.seconds();
    if (now - last_progress < progress_every) return;
    last_progress = now;
    const double done = static_cast<double>(k - first_step);
    const double per_step = done > 0 ? now / done : 0;
    const double left = per_step * static_cast<double>(until_step - k);
    const std::string line = fmt::format(
        "t = {:.4f} s of {:g} s ({:.1f}%), wall {}, left {}, {:.3g} particle-steps/s, {:.3g} "
        "steps/s",
        static_cast<double>(k) * dt, c.run.end_time,
        steps > 0 ? 100.0 * static_cast<double>(k) / static_cast<double>(steps) : 100.0,
        clock_text(wall_clock.seconds()), clock_text(left),
        now > 0 ? done * static_cast<double>(solver.particles().size()) / now : 0.0,
        now > 0 ? done / now : 0.0);
    if (on_terminal) {
      std::fprintf(stderr, "\r\033[K%s", line.c_str());
      std::fflush(stderr);
    } else {
      log->info("progress: {}", line);
    }
  };
  const auto clear_progress = [&]() {
    if (on_terminal) std::fputs("\r\033[K", stderr);
  };

  if (const auto problem = particle_problem(solver, box, c.run.max_speed)) fail(*problem);
  last_good = capture();
  int exit_code = 0;
  // A write that fails (full disk, file size limit, I/O error) stops the run like any failure.
  try {
    for (std::int64_t k = state.run_step + n; k <= until_step; k += n) {
      try {
        if (gas) {
          gas->step();
        } else {
          solver.step();
        }
      } catch (const RunError& e) {
        clear_progress();
        const std::string what = e.what();
        const bool linear_solver = what.find("did not converge") != std::string::npos;
        fail(fmt::format(
            "{} (at t = {:.6g} s, step {}){}", what, solver.time(), solver.step_count(),
            linear_solver ? "; likely causes: a tolerance the solver cannot reach "
                            "(gas.pressure_tolerance, gas.momentum_tolerance), or a gas "
                            "state already diverging (see the last gas snapshot)"
                          : ""));
      }
      state.run_step = k;
      Stopwatch output_clock;
      snapshots.maybe_write(solver.time(), dt);
      output_seconds += output_clock.seconds();
      const Request request = control.poll(reached(k, control_files_every));
      const bool scheduled = reached(k, checkpoint_every);
      const bool last = k == until_step;
      const bool checkpoint = scheduled || last || request != Request::none;
      if (checkpoint || reached(k, health_every)) {
        std::optional<std::string> problem = particle_problem(solver, box, c.run.max_speed);
        if (!problem && gas) problem = gas_problem(gas->solver());
        if (problem) {
          clear_progress();
          fail(*problem);
        }
        if (checkpoint || reached(k, good_state_every)) last_good = capture();
      }
      if (checkpoint) {
        output_clock.restart();
        const fs::path path = save(*last_good);
        output_seconds += output_clock.seconds();
        if (gas) gas->write_profile();
        // The lists are rebuilt at the next step, and the gas's solvers start afresh, as a run
        // resumed from this checkpoint does.
        solver.particles_changed();
        if (gas) gas->solver().flow().restart_solvers();
        if (request != Request::none) {
          clear_progress();
          log->info("{}: checkpoint {} at t = {:.6g} s (step {})",
                    request == Request::stop ? "stop requested" : "save-state requested",
                    path.string(), solver.time(), solver.step_count());
        }
        if ((request == Request::stop && k < steps) || (last && until_step < steps)) {
          clear_progress();
          log->info(
              "stopped at t = {:.6g} s (step {}, run phase {:.6g} of {:g} s); go on with "
              "`ember resume {}` (exit code {})",
              solver.time(), solver.step_count(), static_cast<double>(k) * dt, c.run.end_time,
              out.string(), exit_stopped);
          exit_code = exit_stopped;
          break;
        }
      }
      if (reached(k, log_every)) {
        clear_progress();
        log->info("t = {:.4f} s ({:.0f}%), {} contacts, {} wall contacts", solver.time(),
                  100.0 * static_cast<double>(k) / static_cast<double>(steps),
                  solver.statistics().particle_contacts, solver.statistics().wall_contacts);
        if (gas) log->info("{}", gas->log_line());
      }
      progress(k);
    }
  } catch (const WriteError& e) {
    clear_progress();
    fail(
        fmt::format("{} (at t = {:.6g} s, step {}); likely causes: a full disk or quota, or a "
                    "file size limit (ulimit -f)",
                    e.what(), solver.time(), solver.step_count()));
  }
  clear_progress();
  const bool stopped = exit_code == exit_stopped;
  const double run_seconds = run_clock.seconds();
  if (!stopped) {
    snapshots.write(solver.time());
    if (gas) gas->finish();
  }

  // summary.json, also when stopped (then "finished": false): the figures so far.
  const double particles = static_cast<double>(solver.particles().size());
  const double done_steps = static_cast<double>(state.run_step - first_step);
  const double rate = done_steps > 0 ? particles * done_steps / run_seconds : 0.0;
  const double simulated = done_steps * dt;
  std::string walls_json;
  for (std::size_t w = 0; w < setup.walls.walls.size(); ++w) {
    walls_json += fmt::format("{}    \"{}\": {:.9g}", w ? ",\n" : "", setup.walls.walls[w].name,
                              solver.wall_heat_rate(w));
  }
  write_file_atomically(out / "summary.json", [&](std::ostream& o) {
    o << fmt::format(
        "{{\n  \"case\": \"{}\",\n  \"particles\": {},\n  \"time\": {:.9g},\n  \"dem_steps\": {},\n"
        "  \"settle_time\": {:.9g},\n  \"settle_mean_kinetic_energy\": {:.9g},\n"
        "  \"wall_seconds\": {:.6g},\n  \"threads\": {},\n"
        "  \"particle_steps_per_second\": {:.6g},\n  \"neighbour_rebuilds\": {},\n"
        "  \"resumed\": {},\n  \"finished\": {},\n  \"run_phase_time\": {:.9g},\n"
        "  \"simulated_seconds_per_wall_hour\": {:.6g},\n"
        "  \"particle_output_and_checkpoint_seconds\": {:.6g},\n"
        "  \"wall_heat_rate_into_particles_W\": {{\n{}\n  }}{}\n}}\n",
        c.name, solver.particles().size(), solver.time(), solver.step_count(), state.settle_time,
        state.settle_mean_kinetic_energy, wall_clock.seconds(), omp_get_max_threads(), rate,
        solver.statistics().rebuilds, resuming ? "true" : "false", stopped ? "false" : "true",
        static_cast<double>(state.run_step) * dt,
        run_seconds > 0 ? simulated / run_seconds * 3600.0 : 0.0, output_seconds, walls_json,
        gas ? ",\n" + gas->summary_json() : std::string());
  });
  if (stopped) return exit_code;
  log->info(
      "done: t = {:.4f} s, {} steps in {:.1f} s; {:.3g} particle-steps/s over the run "
      "phase; {} snapshots",
      solver.time(), solver.step_count(), wall_clock.seconds(), rate, snapshots.count());
  return 0;
}

}  // namespace ember::app
