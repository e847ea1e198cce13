#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "io/segments_csv.hpp"
#include "io/vtk_mesh.hpp"
#include "io/vtk_particles.hpp"
#include "io_test_support.hpp"
#include "mesh/mesh_builder.hpp"

namespace ember::io {
namespace {

// The first python3 that has numpy and matplotlib: $EMBER_PYTHON, then PATH, then the system's
// (a pyenv shim on PATH may lack the Debian packages).
std::string python_with_matplotlib() {
  std::vector<std::string> candidates;
  if (const char* p = std::getenv("EMBER_PYTHON")) candidates.emplace_back(p);
  candidates.emplace_back("python3");
  candidates.emplace_back("/usr/bin/python3");
  for (const std::string& python : candidates) {
    const std::string probe = python + " -c 'import numpy, matplotlib' > /dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) return python;
  }
  return "";
}

// tools/plot_bed.py reads a .vtp and a walls CSV written by ember and draws a PNG of some size.
TEST(PlotBed, DrawsAPngFromOurVtpAndWalls) {
  const std::string python = python_with_matplotlib();
  if (python.empty()) GTEST_SKIP() << "no python3 with numpy and matplotlib";
  const auto folder = test::fresh_folder();

  // A little bed, 150 mm wide, with a temperature gradient to colour.
  dem::ParticleStore<2> particles;
  for (int i = 0; i < 400; ++i) {
    const int column = i % 20, row = i / 20;  // a lattice of 20 a row
    const double x = 0.005 + 0.007 * column, y = 0.005 + 0.007 * row;
    particles.add(i, Vec2{{x, y}}, 0.003, 1e-4, 1e-10, 0.08, 273.0 + 100.0 * y / 0.14);
  }
  write_particles_vtp(folder / "p.vtp", particles, 0.5);
  write_segments_csv(folder / "walls.csv",
                     {{Vec2{{0.0, 0.0}}, Vec2{{0.15, 0.0}}},
                      {Vec2{{0.0, 0.0}}, Vec2{{0.0, 0.2}}},
                      {Vec2{{0.15, 0.0}}, Vec2{{0.15, 0.2}}}},
                     {"bottom", "left", "right"});

  const auto png = folder / "bed.png";
  const std::string command =
      python + " " + EMBER_SOURCE_DIR + "/tools/plot_bed.py " + (folder / "p.vtp").string() +
      " --walls " + (folder / "walls.csv").string() + " -o " + png.string() +
      " --title 'test bed' --field temperature > " + (folder / "log.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << test::read_bytes(folder / "log.txt");
  ASSERT_TRUE(std::filesystem::exists(png));
  const std::string bytes = test::read_bytes(png);
  EXPECT_EQ(bytes.substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_GT(bytes.size(), 20'000u) << "a picture of 400 coloured circles is not this small";
}

// Runs a tools/ script with arguments, its output into folder/log.txt; returns the exit status.
int run_tool(const std::string& python, const std::string& script, const std::string& arguments,
             const std::filesystem::path& folder) {
  const std::string command = python + " " + EMBER_SOURCE_DIR + "/tools/" + script + " " +
                              arguments + " > " + (folder / "log.txt").string() + " 2>&1";
  return std::system(command.c_str());
}

// A PNG of some size: the signature, and more bytes than an empty picture takes.
void expect_png(const std::filesystem::path& png, std::size_t at_least) {
  ASSERT_TRUE(std::filesystem::exists(png)) << png;
  const std::string bytes = test::read_bytes(png);
  EXPECT_EQ(bytes.substr(0, 8), "\x89PNG\r\n\x1a\n") << png;
  EXPECT_GT(bytes.size(), at_least) << png;
}

// plot_bed.py --gas: arrows from the cells of a gas .vtu (quadrilaterals here) over the particles.
TEST(PlotBed, DrawsGasArrowsFromOurVtu) {
  const std::string python = python_with_matplotlib();
  if (python.empty()) GTEST_SKIP() << "no python3 with numpy and matplotlib";
  const auto folder = test::fresh_folder();
  dem::ParticleStore<2> particles;
  for (int i = 0; i < 100; ++i) {
    const int column = i % 20, row = i / 20;  // a lattice of 20 a row
    const double x = 0.005 + 0.007 * column, y = 0.005 + 0.007 * row;
    particles.add(i, Vec2{{x, y}}, 0.003, 1e-4, 1e-10, 0.08, 273.0 + 100.0 * y / 0.14);
  }
  write_particles_vtp(folder / "p.vtp", particles, 0.5);
  const mesh::Mesh m = mesh::make_rectangle_mesh(15, 20, 0.15, 0.2);
  std::vector<double> u_x, u_y;
  for (int c = 0; c < m.n_cells(); ++c) {     // a swirl: every arrow a different direction
    const int column = c % 15, row = c / 15;  // cells of 15 a row
    const double x = 0.01 * column - 0.07, y = 0.01 * row - 0.1;
    u_x.push_back(-10.0 * y);
    u_y.push_back(10.0 * x);
  }
  write_mesh_vtu(folder / "gas.vtu", m, {{"u_x", &u_x}, {"u_y", &u_y}}, 0.5);

  const std::string common = (folder / "p.vtp").string() + " --title 'gas test'";
  ASSERT_EQ(
      run_tool(python, "plot_bed.py", common + " -o " + (folder / "bare.png").string(), folder), 0)
      << test::read_bytes(folder / "log.txt");
  ASSERT_EQ(run_tool(python, "plot_bed.py",
                     common + " --gas " + (folder / "gas.vtu").string() + " -o " +
                         (folder / "gas.png").string(),
                     folder),
            0)
      << test::read_bytes(folder / "log.txt");
  expect_png(folder / "gas.png", 20'000u);
  EXPECT_GT(test::read_bytes(folder / "gas.png").size(),
            test::read_bytes(folder / "bare.png").size() + 10'000u)
      << "300 arrows add more than this to the picture";
  // A .vtp given as the gas file has no u_x: refused, with a message naming the array.
  EXPECT_NE(run_tool(python, "plot_bed.py",
                     common + " --gas " + (folder / "p.vtp").string() + " -o " +
                         (folder / "bad.png").string(),
                     folder),
            0);
  EXPECT_NE(test::read_bytes(folder / "log.txt").find("u_x"), std::string::npos);
}

// tools/plot_tube.py on a tiny run folder: probes.csv and tube_profile.csv as ember writes them.
TEST(PlotTube, DrawsProbesAndProfilePngs) {
  const std::string python = python_with_matplotlib();
  if (python.empty()) GTEST_SKIP() << "no python3 with numpy and matplotlib";
  const auto folder = test::fresh_folder();
  {
    std::ofstream probes(folder / "probes.csv");
    probes << "time,bed_temperature";
    for (const char* a : {"7.5", "52.5", "97.5", "142.5", "187.5"})
      probes << ",solids_fraction_" << a << ",h_gas_" << a << ",h_particle_" << a;
    probes << "\n";
    for (int row = 0; row < 6; ++row) {
      probes << 0.3 + 0.001 * row << ",273.1";
      for (int a = 0; a < 5; ++a)
        probes << "," << 0.1 * a + 0.01 * row << "," << 30 + 5 * a + row << "," << 0.5 * a;
      probes << "\n";
    }
    std::ofstream profile(folder / "tube_profile.csv");
    profile << "# time averages over 6 gas steps from run-phase time 0 s; T_wall 373 K, mean "
               "T_bed 273.1 K; angle clockwise from the top of the tube [deg]\n"
               "angle,solids_fraction,h_gas,h_particle\n";
    for (int b = 0; b < 24; ++b)
      profile << 7.5 + 15 * b << "," << 0.2 + 0.01 * b << "," << 40 + (b % 12) << "," << 0.1 * b
              << "\n";
  }
  ASSERT_EQ(run_tool(python, "plot_tube.py", folder.string(), folder), 0)
      << test::read_bytes(folder / "log.txt");
  expect_png(folder / "probes.png", 20'000u);
  expect_png(folder / "tube_profile.png", 20'000u);
}

// tools/plot_sweep.py on a parent folder holding two of the five cases: the velocity and the
// diameter come from the resolved case in run.log, the missing cases are named; then from the
// sweep.csv it wrote plus one run folder, whose row replaces the table's. Case 1 has the
// standard errors of session 12 (h particle's null: too few blocks), case 4 none: both plot,
// and the table keeps what each has.
TEST(PlotSweep, DrawsFiguresAndTableFromASubsetOfCases) {
  const std::string python = python_with_matplotlib();
  if (python.empty()) GTEST_SKIP() << "no python3 with numpy and matplotlib";
  const auto folder = test::fresh_folder();
  struct Run {
    const char* name;
    const char* diameter;
    double h_gas;
    const char* errors;
  };
  for (const Run& run :
       {Run{"case1", "0.001", 95.0,
            ", \"blocks\": 20, \"standard_error\": {\"solids_fraction\": 0.01, \"h_gas\": 2.5, "
            "\"h_particle\": null}"},
        Run{"case4", "0.0015", 70.0, ""}}) {
    const auto dir = folder / "runs" / run.name;
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "summary.json")
        << "{\"case\": \"" << run.name << "\", \"time\": 20, \"tube\": {\"statistics_start\": 10, "
        << "\"statistics_end\": 20, \"samples\": 200000, \"wall_temperature\": 373, "
        << "\"bed_temperature\": 300, \"solids_fraction\": 0.3, \"h_gas\": " << run.h_gas
        << ", \"h_particle\": 1.2" << run.errors << "}}\n";
    // The head of run.log: the resolved case between two log lines, as ember run writes it.
    const std::string yaml = std::string("name: \"") + run.name +
                             "\"\nparticles:\n  diameter: " + run.diameter +
                             "\n  density: 2600\n"
                             "gas:\n  boundaries:\n"
                             "    - patch: \"outlet\"\n      type: pressure_outlet\n"
                             "    - patch: \"inlet\"\n      type: velocity_inlet\n"
                             "      velocity: [0, 1.2]\n      temperature: 273\n"
                             "coupling:\n  dem_steps: 10\n\n";
    std::ofstream(dir / "run.log") << "[10:00:00] ember run case.yaml -> out (2 threads)\n"
                                   << "[10:00:00] resolved case:\n"
                                   << yaml << "[10:00:01] mesh bed.geo: 7842 cells\n";
  }
  ASSERT_EQ(run_tool(python, "plot_sweep.py", (folder / "runs").string(), folder), 0)
      << test::read_bytes(folder / "log.txt");
  const std::string log = test::read_bytes(folder / "log.txt");
  EXPECT_NE(log.find("missing from the sweep: case 2, case 3, case 5"), std::string::npos) << log;
  expect_png(folder / "runs" / "fig14.png", 20'000u);
  expect_png(folder / "runs" / "fig15.png", 20'000u);
  const std::string table = test::read_bytes(folder / "runs" / "sweep.csv");
  EXPECT_NE(table.find("case1,1,"), std::string::npos) << table;
  EXPECT_NE(table.find(",1.2,0.0015,200000,"), std::string::npos) << table;
  EXPECT_NE(table.find(",0.3,95,1.2,20,0.01,2.5,\r\n"), std::string::npos) << table;
  EXPECT_NE(table.find(",0.3,70,1.2,,,,\r\n"), std::string::npos) << table;

  // Redrawn from that sweep.csv with case 4's folder again, after its run moved on (h gas 70 ->
  // 72): the table's case 1 stays, case 4 is the folder's.
  std::ofstream(folder / "runs" / "case4" / "summary.json")
      << "{\"case\": \"case4\", \"time\": 20, \"tube\": {\"statistics_start\": 10, "
      << "\"statistics_end\": 20, \"samples\": 200001, \"wall_temperature\": 373, "
      << "\"bed_temperature\": 300, \"solids_fraction\": 0.3, \"h_gas\": 72.0, "
      << "\"h_particle\": 1.2}}\n";
  const auto redrawn = folder / "redrawn";
  ASSERT_EQ(run_tool(python, "plot_sweep.py",
                     (folder / "runs" / "sweep.csv").string() + " " +
                         (folder / "runs" / "case4").string() + " -o " + redrawn.string(),
                     folder),
            0)
      << test::read_bytes(folder / "log.txt");
  expect_png(redrawn / "fig15.png", 20'000u);
  const std::string merged = test::read_bytes(redrawn / "sweep.csv");
  EXPECT_NE(merged.find("case1,1,"), std::string::npos) << merged;
  EXPECT_NE(merged.find(",200001,10,20,373,300,0.3,72.0,"), std::string::npos) << merged;
  EXPECT_EQ(merged.find("\ncase4,"), merged.rfind("\ncase4,")) << merged;  // one row of case 4
}

// tools/block_length.py on a probe series of known statistics: an AR(1) series x_t = phi x_t-1
// + e_t (unit innovations) has the standard error of its mean 1 / ((1 - phi) sqrt(N)) for N
// samples (e.g. Flyvbjerg & Petersen 1989); blocks of one sample give sigma_x / sqrt(N), low by
// sqrt((1 + phi) / (1 - phi)) = sqrt(19) at phi = 0.9. White noise gives 1 / sqrt(N) for any
// block. Rows before the statistics window and repeated rows must not count.
TEST(BlockLength, StandardErrorOfSeriesOfKnownCorrelation) {
  const std::string python = python_with_matplotlib();
  if (python.empty()) GTEST_SKIP() << "no python3 with numpy";
  const auto folder = test::fresh_folder();
  const double settle = 0.5, start = 10.0, interval = 1e-3, phi = 0.9;
  const int samples = 100'000;  // 100 s of gas in the window
  std::mt19937 rng(12345);
  std::normal_distribution<double> normal(0.0, 1.0);
  {
    std::ofstream csv(folder / "probes.csv");
    csv << "time,bed_temperature,h_gas_7.5,solids_fraction_7.5\n";
    // The run's first row, one gas step after its start, 0.3 ms before the schedule's first:
    // dropped, not counted as a repeat. Before the window: values far off, which must not count.
    csv << settle + start - 1.0 - 3e-4 << ",300,1e6,1e6\n";
    for (int i = 0; i < 1000; ++i) {
      csv << settle + start - 1.0 + i * interval << ",300,1e6,1e6\n";
    }
    double x = 0;
    for (int i = 0; i < samples; ++i) {
      x = phi * x + normal(rng);
      const double t = settle + start + i * interval;
      csv << std::setprecision(12) << t << ",300," << x << "," << normal(rng) << "\n";
      // Every 7th row written twice one gas step later, as runs before session 12 did.
      if (i % 7 == 3) csv << t + 5e-5 << ",300,1e6,1e6\n";
    }
  }
  std::ofstream(folder / "summary.json")
      << "{\"settle_time\": " << settle << ", \"tube\": {\"statistics_start\": " << start
      << ", \"statistics_end\": " << start + (samples - 1) * interval << "}}\n";

  const auto table = folder / "errors.csv";
  ASSERT_EQ(
      run_tool(python, "block_length.py",
               folder.string() + " --blocks 0.001 0.01 1 50 100 --csv " + table.string(), folder),
      0)
      << test::read_bytes(folder / "log.txt");
  const std::string log = test::read_bytes(folder / "log.txt");
  EXPECT_NE(log.find("100000 rows"), std::string::npos) << log;
  // i % 7 == 3 for i < 100,000: 14,286 repeats.
  EXPECT_NE(log.find("(14286 repeated rows dropped)"), std::string::npos) << log;

  // column -> mean, then the errors for the five block lengths ("" for fewer than two blocks).
  std::map<std::string, std::vector<std::string>> rows;
  std::istringstream lines(test::read_bytes(table));
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line.substr(0, 13), "column,mean,s") << line;
  while (std::getline(lines, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream cell_stream(line);
    for (std::string c; std::getline(cell_stream, c, ',');) cells.push_back(c);
    if (line.back() == ',') cells.emplace_back();
    ASSERT_EQ(cells.size(), 7u) << line;
    rows[cells[0]] = {cells.begin() + 1, cells.end()};
  }
  ASSERT_EQ(rows.size(), 2u);
  const auto& ar = rows["h_gas_7.5"];
  const auto& white = rows["solids_fraction_7.5"];
  const double n = samples;
  // The means: near 0 (the far-off rows left out would move them by some 10 or 6e3).
  EXPECT_LT(std::abs(std::stod(ar[0])), 0.15);
  EXPECT_LT(std::abs(std::stod(white[0])), 0.02);
  // Blocks of 1 s (1,000 samples, 100 blocks, some 20 correlation times each): the exact error
  // to the estimate's own scatter (1 / sqrt(2 x 99) = 7%) and bias (1%).
  EXPECT_NEAR(std::stod(ar[3]), 1.0 / ((1 - phi) * std::sqrt(n)), 0.2 / ((1 - phi) * std::sqrt(n)));
  // Blocks of one sample: sigma_x / sqrt(N), sigma_x^2 = 1 / (1 - phi^2), to 5%.
  const double naive = std::sqrt(1.0 / (1 - phi * phi) / n);
  EXPECT_NEAR(std::stod(ar[1]), naive, 0.05 * naive);
  // White noise: 1 / sqrt(N) for short and long blocks.
  EXPECT_NEAR(std::stod(white[1]), 1.0 / std::sqrt(n), 0.05 / std::sqrt(n));
  EXPECT_NEAR(std::stod(white[3]), 1.0 / std::sqrt(n), 0.2 / std::sqrt(n));
  // 50 s blocks: two of them, an error; 100 s: one block, none.
  EXPECT_FALSE(ar[4].empty());
  EXPECT_TRUE(ar[5].empty()) << ar[5];
}

// Bad input: a clear message naming the file and a non-zero exit.
TEST(BlockLength, MissingSeriesOrWindowIsAnError) {
  const std::string python = python_with_matplotlib();
  if (python.empty()) GTEST_SKIP() << "no python3 with numpy";
  const auto folder = test::fresh_folder();
  std::ofstream(folder / "summary.json") << "{\"tube\": {\"statistics_start\": 1}}\n";
  EXPECT_NE(run_tool(python, "block_length.py", folder.string(), folder), 0);
  EXPECT_NE(test::read_bytes(folder / "log.txt").find("probes.csv"), std::string::npos)
      << test::read_bytes(folder / "log.txt");
  std::ofstream(folder / "probes.csv") << "time,h_gas_7.5\n0,1\n0.001,2\n0.002,3\n";
  std::ofstream(folder / "summary.json") << "{}\n";
  EXPECT_NE(run_tool(python, "block_length.py", folder.string(), folder), 0);
  EXPECT_NE(test::read_bytes(folder / "log.txt").find("--start"), std::string::npos)
      << test::read_bytes(folder / "log.txt");
  EXPECT_NE(run_tool(python, "block_length.py", folder.string() + " --start 0 --blocks 0", folder),
            0);
  EXPECT_NE(test::read_bytes(folder / "log.txt").find("--blocks"), std::string::npos)
      << test::read_bytes(folder / "log.txt");
}

// tools/near_tube.py: the beads within the gap of the tube's circle and in the sector, and their
// contacts on the tube's polygon (walls.csv), from a run folder's window (particles.pvd from
// settle_time + statistics_start, a repeat one gas step after a snapshot dropped) or from .vtp
// files. Expected values: the beads placed here.
TEST(NearTube, CountsTheBeadsBesideTheTubeAndTheirTemperatureAndSpeed) {
  const std::string python = python_with_matplotlib();
  if (python.empty()) GTEST_SKIP() << "no python3 with numpy";
  const auto folder = test::fresh_folder();
  const double cx = 0.075, cy = 0.08, big_r = 0.02, r = 5e-4;
  // One snapshot: at `temperature`, beads at gap `gap` [m] from the tube at these angles
  // (clockwise from the top), speed 0.1 m/s; and one far above the tube, at 500 K.
  const auto snapshot = [&](const std::string& name, double time, double temperature) {
    dem::ParticleStore<2> p;
    const std::vector<std::pair<double, double>> beads{{0.0, 0.0},   {20.0, 5e-5}, {-25.0, 0.0},
                                                       {10.0, 3e-4}, {90.0, 0.0},  {180.0, 0.0}};
    int id = 0;
    for (const auto& [degrees, gap] : beads) {
      const double a = degrees * std::numbers::pi / 180.0, d = big_r + r + gap;
      p.add(id++, Vec2{{cx + d * std::sin(a), cy + d * std::cos(a)}}, r, 1e-6, 1e-13, 1e-3,
            degrees == 90.0 ? 280.0 : temperature);
      p.v[0].back() = 0.06;
      p.v[1].back() = -0.08;
    }
    p.add(id, Vec2{{cx, cy + 0.05}}, r, 1e-6, 1e-13, 1e-3, 500.0);
    write_particles_vtp(folder / name, p, time);
  };
  // The top sector (-30 to 30 deg) within 0.1 mm: the beads at 0, 20 and -25 deg, not the one
  // 0.3 mm off at 10 deg.
  snapshot("a.vtp", 1.0, 300.0);
  ASSERT_EQ(run_tool(python, "near_tube.py", (folder / "a.vtp").string(), folder), 0)
      << test::read_bytes(folder / "log.txt");
  std::string log = test::read_bytes(folder / "log.txt");
  EXPECT_NE(log.find("beads 3\n"), std::string::npos) << log;
  EXPECT_NE(log.find("temperature 300 K"), std::string::npos) << log;
  EXPECT_NE(log.find("speed 0.1 m/s"), std::string::npos) << log;
  // The side (60-120 deg): the bead at 280 K; a wider gap takes the 10 deg bead too.
  ASSERT_EQ(
      run_tool(python, "near_tube.py", (folder / "a.vtp").string() + " --sector 60 120", folder),
      0);
  EXPECT_NE(test::read_bytes(folder / "log.txt").find("temperature 280 K"), std::string::npos);
  ASSERT_EQ(run_tool(python, "near_tube.py", (folder / "a.vtp").string() + " --gap 4e-4", folder),
            0);
  EXPECT_NE(test::read_bytes(folder / "log.txt").find("beads 4\n"), std::string::npos);

  // A run folder: the window starts at 0.5 + 1 s; its snapshots at 300 and 320 K, one repeat.
  snapshot("b.vtp", 1.6, 320.0);
  snapshot("c.vtp", 1.60005, 999.0);
  snapshot("early.vtp", 1.4, 999.0);
  std::ofstream(folder / "particles.pvd")
      << "<VTKFile type=\"Collection\"><Collection>\n"
         "<DataSet timestep=\"1.4\" group=\"\" part=\"0\" file=\"early.vtp\"/>\n"
         "<DataSet timestep=\"1.5\" group=\"\" part=\"0\" file=\"a.vtp\"/>\n"
         "<DataSet timestep=\"1.6\" group=\"\" part=\"0\" file=\"b.vtp\"/>\n"
         "<DataSet timestep=\"1.60005\" group=\"\" part=\"0\" file=\"c.vtp\"/>\n"
         "</Collection></VTKFile>\n";
  std::ofstream(folder / "summary.json")
      << "{\"settle_time\": 0.5, \"tube\": {\"statistics_start\": 1.0}}\n";
  ASSERT_EQ(run_tool(python, "near_tube.py", folder.string(), folder), 0)
      << test::read_bytes(folder / "log.txt");
  log = test::read_bytes(folder / "log.txt");
  EXPECT_NE(log.find("2 snapshots"), std::string::npos) << log;
  EXPECT_NE(log.find("temperature 310 K"), std::string::npos) << log;

  // The contacts on the mesh's polygon (walls.csv: a 360-gon on the circle, vertices at whole
  // degrees): two beads at 300 K pressed 2 um into the middles of two segments (0.5 and -10.5
  // deg), so a^2 = r^2 - (r - 2 um)^2 (Eqs. 16-17); one on the circle, not touching the
  // polygon inside it. Conduction 2 k a (T_wall - T) each, h over the sector's surface
  // (R x 60 deg x d) and T_wall - T_bed.
  {
    std::ofstream walls(folder / "walls.csv");
    walls << std::setprecision(17) << "x0,y0,x1,y1,wall\n";
    for (int k = 0; k < 360; ++k) {
      const double a0 = k * std::numbers::pi / 180.0, a1 = (k + 1) * std::numbers::pi / 180.0;
      walls << cx + big_r * std::sin(a0) << "," << cy + big_r * std::cos(a0) << ","
            << cx + big_r * std::sin(a1) << "," << cy + big_r * std::cos(a1) << ",tube\n";
    }
    walls << "0,0,0.15,0,inlet\n";
    dem::ParticleStore<2> p;
    const double inner = big_r * std::cos(0.5 * std::numbers::pi / 180.0);  // mid-segment
    int id = 0;
    for (const double degrees : {0.5, -10.5}) {
      const double a = degrees * std::numbers::pi / 180.0, d = inner + r - 2e-6;
      p.add(id++, Vec2{{cx + d * std::sin(a), cy + d * std::cos(a)}}, r, 1e-6, 1e-13, 1e-3, 300.0);
    }
    p.add(id, Vec2{{cx, cy + big_r + r}}, r, 1e-6, 1e-13, 1e-3, 300.0);
    write_particles_vtp(folder / "pressed.vtp", p, 0.0);
  }
  ASSERT_EQ(run_tool(python, "near_tube.py",
                     (folder / "pressed.vtp").string() + " --walls " +
                         (folder / "walls.csv").string() + " --bed-temperature 273",
                     folder),
            0)
      << test::read_bytes(folder / "log.txt");
  log = test::read_bytes(folder / "log.txt");
  const double a = std::sqrt(r * r - (r - 2e-6) * (r - 2e-6));
  const double heat = 2 * 2 * 0.77 * a * (373.0 - 300.0);
  const double h = heat / (big_r * std::numbers::pi / 3 * 2 * r * (373.0 - 273.0));
  const auto printed = [&](const std::string& key) {
    const auto at = log.find(key);
    EXPECT_NE(at, std::string::npos) << key << "\n" << log;
    return at == std::string::npos ? 0.0 : std::stod(log.substr(at + key.size()));
  };
  EXPECT_NE(log.find("touching the tube's polygon 2,"), std::string::npos) << log;
  EXPECT_NEAR(printed("contact radius "), 1e6 * a, 1e-3 * 1e6 * a);
  EXPECT_NEAR(printed("contact conduction "), heat, 1e-3 * heat);
  EXPECT_NEAR(printed("h particle "), h, 1e-3 * h);

  EXPECT_NE(run_tool(python, "near_tube.py", (folder / "none.vtp").string(), folder), 0);
  EXPECT_NE(test::read_bytes(folder / "log.txt").find("none.vtp"), std::string::npos);
}

}  // namespace
}  // namespace ember::io
