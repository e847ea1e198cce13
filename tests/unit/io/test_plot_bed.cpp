#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "io/segments_csv.hpp"
#include "io/vtk_particles.hpp"
#include "io_test_support.hpp"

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
    const double x = 0.005 + 0.007 * (i % 20), y = 0.005 + 0.007 * (i / 20);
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

}  // namespace
}  // namespace ember::io
