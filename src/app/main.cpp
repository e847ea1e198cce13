// ember: CFD-DEM for fluidized beds with heat transfer. Command line entry point.
//
// Exit codes: 0 success, 1 unexpected failure, 2 bad input (case, mesh, restart, checkpoint),
// 3 the run failed (instability, escaped particle, bed that will not settle), 4 stopped on
// request after writing a checkpoint, 130 aborted by a second SIGINT / SIGTERM
// (docs/run-control.md).
#include <omp.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "app/bench_cfd.hpp"
#include "app/bench_dem.hpp"
#include "app/case_setup.hpp"
#include "app/mesh_report.hpp"
#include "app/run_case.hpp"
#include "config/schema.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace {

int run_cli(int argc, char** argv) {
  using namespace ember;
  CLI::App cli{"ember: CFD-DEM simulation of fluidized beds with heat transfer"};
  cli.require_subcommand(1);

  std::string case_file;
  app::RunOptions run_options;
  int threads = 0;
  auto* run = cli.add_subcommand("run", "run a case");
  run->add_option("case", case_file, "case file (YAML)")->required();
  run->add_option("-o,--output", run_options.output, "output folder (default: runs/<case name>)");
  run->add_flag("--overwrite", run_options.overwrite, "replace an earlier run in the folder");
  run->add_option("-t,--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS or all)");
  run->add_option("--restart", run_options.restart,
                  "go on from this checkpoint (checkpoint_<step>.h5) of the same case");
  run->add_option(
      "--until", run_options.until,
      "stop with a checkpoint (exit code 4) at this simulated time of the run phase [s]");

  std::filesystem::path resume_folder;
  double resume_until = -1;
  auto* resume = cli.add_subcommand("resume", "go on with a run from its newest checkpoint");
  resume->add_option("folder", resume_folder, "output folder of the run")->required();
  int resume_threads = 0;
  resume->add_option("-t,--threads", resume_threads,
                     "OpenMP threads (default: OMP_NUM_THREADS or all)");
  resume->add_option("--until", resume_until,
                     "stop with a checkpoint (exit code 4) at this simulated time of the run "
                     "phase [s]");

  auto* check = cli.add_subcommand("check", "validate a case (and its mesh) without running it");
  check->add_option("case", case_file, "case file (YAML)")->required();

  cli.add_subcommand("schema", "print every case-file key as a Markdown table");

  std::filesystem::path mesh_vtu = "mesh.vtu";
  auto* mesh_cmd = cli.add_subcommand("mesh", "the case's mesh: size, quality, and a .vtu file");
  mesh_cmd->add_option("case", case_file, "case file (YAML)")->required();
  mesh_cmd->add_option("-o,--output", mesh_vtu, "the .vtu to write")->capture_default_str();

  app::BenchDemOptions bench_options;
  auto* bench = cli.add_subcommand("bench", "benchmarks");
  bench->require_subcommand(1);
  auto* bench_dem = bench->add_subcommand("dem", "particle-steps per second of the DEM engine");
  bench_dem->add_option("--case", bench_options.case_file, "case that fills the bed")
      ->capture_default_str();
  bench_dem->add_option("--bed", bench_options.bed, "packed bed (restart file); filled if absent")
      ->capture_default_str();
  bench_dem->add_option("--steps", bench_options.steps, "timed steps per measurement")
      ->capture_default_str();
  bench_dem->add_option("--repeats", bench_options.repeats, "measurements (median reported)")
      ->capture_default_str();
  bench_dem->add_option("--threads", bench_options.threads, "thread counts")->capture_default_str();
  bench_dem->add_option("--states", bench_options.states, "rest and/or agitated")
      ->capture_default_str()
      ->check(CLI::IsMember({"rest", "agitated"}));
  bench_dem->add_flag("--scaling", bench_options.scaling,
                      "cost per particle-step from 1e4 to 1e6 particles instead");

  app::BenchCfdOptions cfd_options;
  auto* bench_cfd =
      bench->add_subcommand("cfd", "wall time of the gas step on the paper's bed-with-tube mesh");
  bench_cfd->add_option("--mesh", cfd_options.mesh, "mesh (.geo or .msh)")->capture_default_str();
  bench_cfd->add_option("--steps", cfd_options.steps, "timed steps per measurement")
      ->capture_default_str();
  bench_cfd->add_option("--repeats", cfd_options.repeats, "measurements (median reported)")
      ->capture_default_str();
  bench_cfd->add_option("--warmup", cfd_options.warmup, "untimed steps first")
      ->capture_default_str();
  bench_cfd->add_option("--threads", cfd_options.threads, "thread counts")->capture_default_str();
  bench_cfd->add_option("--dt", cfd_options.time_step, "time step [s]")->capture_default_str();
  bench_cfd->add_option("--outer", cfd_options.outer, "SIMPLEC iterations per step")
      ->capture_default_str();
  bench_cfd
      ->add_option("--non-orthogonal-correctors", cfd_options.non_orthogonal_correctors,
                   "extra pressure solves per iteration")
      ->capture_default_str();
  bench_cfd->add_option("--pressure-solver", cfd_options.pressure_solver)->capture_default_str();
  bench_cfd->add_option("--pressure-tolerance", cfd_options.pressure_tolerance)
      ->capture_default_str();
  bench_cfd->add_option("--momentum-solver", cfd_options.momentum_solver)->capture_default_str();
  bench_cfd->add_option("--momentum-tolerance", cfd_options.momentum_tolerance)
      ->capture_default_str();
  bench_cfd->add_option("--scalar-solver", cfd_options.scalar_solver, "k, epsilon and T")
      ->capture_default_str();
  bench_cfd->add_option("--scalar-tolerance", cfd_options.scalar_tolerance)->capture_default_str();

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e);
  }

  try {
    if (resume->parsed()) {
      threads = resume_threads;
      run_options.until = resume_until;
    }
    if (threads > 0) omp_set_num_threads(threads);
    if (mesh_cmd->parsed()) return app::mesh_report(case_file, mesh_vtu, std::cout);
    if (cli.got_subcommand("schema")) {
      std::cout << config::schema_markdown();
      return 0;
    }
    if (check->parsed()) {
      (void)app::prepare_case(case_file);
      std::cout << "ok\n";
      return 0;
    }
    if (run->parsed()) {
      const app::CaseSetup setup = app::prepare_case(case_file);
      if (run_options.output.empty())
        run_options.output = std::filesystem::path("runs") / setup.config.name;
      return app::run_case(setup, run_options);
    }
    if (resume->parsed()) {
      run_options.restart = app::newest_checkpoint(resume_folder);
      run_options.output = resume_folder;
      const app::CaseSetup setup =
          app::prepare_case(app::case_of_checkpoint(run_options.restart, resume_folder));
      return app::run_case(setup, run_options);
    }
    if (bench_dem->parsed()) return app::bench_dem(bench_options);
    if (bench_cfd->parsed()) return app::bench_cfd(cfd_options);
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const RunError& e) {
    std::cerr << "run failed: " << e.what() << "\n";
    return 3;
  } catch (const WriteError& e) {  // before the run phase (its own are RunErrors)
    std::cerr << "run failed: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  // A file size limit (ulimit -f) then fails the write with EFBIG, which names the file, instead
  // of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    return run_cli(argc, argv);
  } catch (...) {
    std::fputs("error: unexpected failure\n", stderr);
    return 1;
  }
}
