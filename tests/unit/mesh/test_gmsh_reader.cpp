// Reading .geo and .msh files through Gmsh: the bed geometries of cases/ and the error cases.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <thread>
#include <vector>

#include "core/error.hpp"
#include "mesh/gmsh_reader.hpp"
#include "mesh_checks.hpp"

namespace ember::mesh {
namespace {

using testing::expect_closed_cells;
using testing::expect_consistent_addressing;
using ::testing::HasSubstr;
using testing::total_volume;

const std::filesystem::path source_dir = EMBER_SOURCE_DIR;
const std::filesystem::path data_dir = source_dir / "tests/unit/mesh/data";

// The message of the InputError that `load` throws ("" if it throws none).
template <class F>
std::string input_error(F&& load) {
  try {
    load();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Area of a closed polygon given as its edges (shoelace summed edge by edge, any order).
double polygon_area(const std::vector<std::array<Vec2, 2>>& segments) {
  double a2 = 0.0;
  for (const auto& [p, q] : segments) a2 += cross(p, q);
  return 0.5 * std::abs(a2);
}

struct BedGeometry {
  std::filesystem::path file;
  double width, height, tube_x, tube_y, tube_diameter;
};

// Expected values: the defaults of the .geo files, as the task brief gives them.
const BedGeometry paper_bed{
    source_dir / "cases/paper/bed_with_tube.geo", 0.150, 0.750, 0.075, 0.080, 0.040};
const BedGeometry quick_bed{
    source_dir / "cases/quick/bed_with_tube.geo", 0.060, 0.200, 0.030, 0.035, 0.012};

// Checks the tube patch: a closed polygon inscribed in the circle of the tube.
void expect_tube_polygon(const Mesh& mesh, double cx, double cy, double diameter) {
  const auto segments = mesh.patch_segments("tube");
  ASSERT_GE(segments.size(), 30u);
  const double r = diameter / 2;
  double perimeter = 0.0;
  for (const auto& [p, q] : segments) {
    // Gmsh places the nodes of a Circle on the circle, to round-off.
    EXPECT_NEAR(norm(p - Vec2{{cx, cy}}), r, 1e-12 * r);
    perimeter += norm(q - p);
  }
  // An inscribed N-gon's perimeter is 2 N r sin(pi/N) ~ pi D (1 - pi^2/(6 N^2)).
  const double n = static_cast<double>(segments.size());
  EXPECT_NEAR(perimeter, std::numbers::pi * diameter, std::numbers::pi * diameter * 10.0 / (n * n));
  EXPECT_LT(perimeter, std::numbers::pi * diameter);
  // Closed: walking end 1 -> end 0 visits every segment once and returns to the start.
  const auto nodes = mesh.patch_segment_nodes("tube");
  std::size_t at = 0, steps = 0;
  do {
    const int end = nodes[at][1];
    std::size_t next = nodes.size();
    for (std::size_t j = 0; j < nodes.size(); ++j) {
      if (nodes[j][0] == end) next = j;
    }
    ASSERT_LT(next, nodes.size()) << "open polygon at segment " << at;
    at = next;
    ++steps;
  } while (at != 0 && steps <= nodes.size());
  EXPECT_EQ(steps, nodes.size());
}

void expect_bed(const Mesh& mesh, const BedGeometry& bed) {
  EXPECT_EQ(mesh.patch_names(), (std::vector<std::string>{"inlet", "outlet", "walls", "tube"}));
  expect_consistent_addressing(mesh);
  expect_closed_cells(mesh);
  // Sum of cell areas = the rectangle minus the tube's polygon (exact up to round-off), and the
  // polygon's area is that of a regular inscribed N-gon, (N/2) r^2 sin(2 pi / N), smaller than
  // the circle's by (2 pi / N)^2 / 6 relative.
  const auto tube = mesh.patch_segments("tube");
  const double polygon = polygon_area(tube);
  const double rectangle = bed.width * bed.height;
  EXPECT_NEAR(total_volume(mesh), rectangle - polygon, 1e-12 * rectangle);
  const double r = bed.tube_diameter / 2;
  const double n = static_cast<double>(tube.size());
  const double circle = std::numbers::pi * r * r;
  EXPECT_NEAR(polygon, 0.5 * n * r * r * std::sin(2 * std::numbers::pi / n), 2e-3 * circle);
  EXPECT_LT(polygon, circle);
  EXPECT_GT(polygon, circle * (1 - 1.2 * std::pow(2 * std::numbers::pi / n, 2) / 6));
  expect_tube_polygon(mesh, bed.tube_x, bed.tube_y, bed.tube_diameter);
  // Inlet at y = 0 with outward normal -y; outlet at the top with +y; walls at x = 0 and width.
  const Patch& inlet = mesh.patch("inlet");
  double inlet_length = 0.0;
  for (int f = inlet.start; f < inlet.end(); ++f) {
    EXPECT_NEAR(mesh.face_centres[f][1], 0.0, 1e-15);
    EXPECT_LT(mesh.face_area_vectors[f][1], 0.0);
    inlet_length += mesh.face_areas[f];
  }
  EXPECT_NEAR(inlet_length, bed.width, 1e-12);
  const Patch& outlet = mesh.patch("outlet");
  for (int f = outlet.start; f < outlet.end(); ++f) {
    EXPECT_NEAR(mesh.face_centres[f][1], bed.height, 1e-12);
    EXPECT_GT(mesh.face_area_vectors[f][1], 0.0);
  }
  const Patch& walls = mesh.patch("walls");
  for (int f = walls.start; f < walls.end(); ++f) {
    const double x = mesh.face_centres[f][0];
    EXPECT_TRUE(std::abs(x) < 1e-15 || std::abs(x - bed.width) < 1e-12) << x;
  }
  // Topology, Euler's formula for a planar mesh with one hole: V - E + F = 0.
  EXPECT_EQ(mesh.n_points() - mesh.n_faces() + mesh.n_cells(), 0);
  EXPECT_NEAR(mesh.bounding_box().max[0], bed.width, 1e-15);
  EXPECT_NEAR(mesh.bounding_box().max[1], bed.height, 1e-15);
}

TEST(GmshReader, PaperBed) {
  const Mesh mesh = load_mesh(paper_bed.file);
  std::cout << "[ mesh     ] cases/paper/bed_with_tube.geo: " << mesh.n_cells() << " cells, "
            << mesh.n_faces() << " faces, " << mesh.patch("tube").size << " tube faces\n";
  ::testing::Test::RecordProperty("paper_cells", mesh.n_cells());
  // The brief's target for the paper mesh: about 5,000-8,000 cells.
  EXPECT_GE(mesh.n_cells(), 5000);
  EXPECT_LE(mesh.n_cells(), 8000);
  expect_bed(mesh, paper_bed);
  // Tube cell size 1.5 mm: pi * 40 mm / 1.5 mm = 84 faces on the tube.
  EXPECT_NEAR(mesh.patch("tube").size, 84, 3);
}

TEST(GmshReader, PaperBedWithTubeLayerAndCoarseFreeboard) {
  // The five paper cases' mesh (cases/paper/case1.yaml): a 2 mm layer of quadrangles on the tube,
  // 0.125 mm thick at the wall and 0.5 mm along it, and cells growing to 12 mm above 0.3 m.
  const Mesh mesh = load_mesh(paper_bed.file, {{"tube_cell_size", 0.000125},
                                               {"tube_layer_thickness", 0.002},
                                               {"tube_face_size", 0.0005},
                                               {"freeboard_cell_size", 0.012}});
  std::cout << "[ mesh     ] paper bed, tube layer: " << mesh.n_cells() << " cells\n";
  expect_bed(mesh, paper_bed);
  // pi * 40 mm / 0.5 mm = 251 faces, rounded to a multiple of 24 (the .geo): 240, 60 per quarter.
  const Patch& tube = mesh.patch("tube");
  ASSERT_EQ(tube.size, 240);
  // Every tube face's cell is a quadrangle 0.125 mm thick (Gmsh's first layer is `Size` thick):
  // its centre lies 0.0625 mm from the wall, to the curvature's second order.
  const Vec2 centre{{paper_bed.tube_x, paper_bed.tube_y}};
  const double r = paper_bed.tube_diameter / 2;
  for (int f = tube.start; f < tube.end(); ++f) {
    const int c = mesh.owner[f];
    ASSERT_EQ(mesh.nodes_of_cell(c).size(), 4u) << "face " << f;
    const Vec3& x = mesh.cell_centres[c];
    EXPECT_NEAR(norm(Vec2{{x[0], x[1]}} - centre) - r, 0.0000625, 0.000003) << "face " << f;
    EXPECT_NEAR(mesh.face_areas[f], std::numbers::pi * paper_bed.tube_diameter / 240, 1e-6);
  }
  // Whole faces in every 15-degree bin of the tube statistics: the faces' ends lie on multiples
  // of 1.5 degrees, so every face centre lies 0.75 degrees or more from a bin edge, and each bin
  // holds 10 faces.
  std::vector<int> per_bin(24, 0);
  for (int f = tube.start; f < tube.end(); ++f) {
    const Vec3& x = mesh.face_centres[f];
    double degrees = std::atan2(x[0] - centre[0], x[1] - centre[1]) * 180 / std::numbers::pi;
    if (degrees < 0) degrees += 360;
    EXPECT_GE(std::abs(std::remainder(degrees, 15.0)), 0.75 - 1e-6) << "face " << f;
    ++per_bin[static_cast<std::size_t>(degrees / 15)];
  }
  EXPECT_EQ(per_bin, std::vector<int>(24, 10));
  // Freeboard: the largest cells sit above 0.3 m and reach about half the area of a 12 mm
  // equilateral triangle (0.433 h^2); below, none is more than 1.5 times that of a 6 mm one.
  double largest_below = 0, largest_above = 0;
  for (int c = 0; c < mesh.n_cells(); ++c) {
    double& largest = mesh.cell_centres[c][1] < 0.3 ? largest_below : largest_above;
    largest = std::max(largest, mesh.cell_volumes[c]);
  }
  EXPECT_LT(largest_below, 1.5 * 0.433 * 0.006 * 0.006);
  EXPECT_GT(largest_above, 0.5 * 0.433 * 0.012 * 0.012);
  // Fewer cells than the 0.25 mm triangles of the earlier cases (12,710): 8,782.
  EXPECT_LT(mesh.n_cells(), 9000);
}

TEST(GmshReader, QuickBed) {
  const Mesh mesh = load_mesh(quick_bed.file);
  std::cout << "[ mesh     ] cases/quick/bed_with_tube.geo: " << mesh.n_cells() << " cells\n";
  ::testing::Test::RecordProperty("quick_cells", mesh.n_cells());
  expect_bed(mesh, quick_bed);
  // Tube cell size 1 mm: pi * 12 mm / 1 mm = 38 faces on the tube (Gmsh rounds up per arc).
  EXPECT_NEAR(mesh.patch("tube").size, 38, 3);
}

TEST(GmshReader, ParameterMovesTheTube) {
  BedGeometry moved = quick_bed;
  moved.tube_y = 0.1;
  const Mesh mesh = load_mesh(moved.file, {{"tube_y", 0.1}});
  expect_tube_polygon(mesh, moved.tube_x, moved.tube_y, moved.tube_diameter);
  // A second load in the same process: tube_x defaults to bed_width / 2 in the .geo, and must
  // follow a changed bed_width (no stale default from an earlier run).
  const Mesh wider = load_mesh(quick_bed.file, {{"bed_width", 0.08}});
  EXPECT_NEAR(wider.bounding_box().max[0], 0.08, 1e-15);
  expect_tube_polygon(wider, 0.04, quick_bed.tube_y, quick_bed.tube_diameter);
  // Two at once.
  const Mesh both = load_mesh(quick_bed.file, {{"tube_x", 0.02}, {"tube_diameter", 0.01}});
  expect_tube_polygon(both, 0.02, quick_bed.tube_y, 0.01);
}

TEST(GmshReader, ParametersCanFixInvalidDefaults) {
  // The defaults would put the tube above this 0.03 m high bed; the parameters move it back in.
  const Mesh mesh = load_mesh(quick_bed.file, {{"bed_height", 0.03}, {"tube_y", 0.015}});
  expect_tube_polygon(mesh, quick_bed.tube_x, 0.015, quick_bed.tube_diameter);
}

TEST(GmshReader, UnknownParameterListsDeclaredOnes) {
  const std::string message = input_error([] {
    (void)load_mesh(quick_bed.file, {{"tube_height", 0.1}});
  });
  EXPECT_THAT(message, HasSubstr("unknown mesh parameter 'tube_height'"));
  EXPECT_THAT(message, HasSubstr("bed_height, bed_width, cell_size, tube_cell_size, "
                                 "tube_diameter, tube_x, tube_y"));
}

TEST(GmshReader, GeoRefusesATubeOutsideTheBed) {
  // The .geo's own Error() check reaches the user through Gmsh's log.
  const std::string message = input_error([] {
    (void)load_mesh(quick_bed.file, {{"tube_y", 0.5}});
  });
  EXPECT_THAT(message, HasSubstr("must lie inside the bed"));
}

TEST(GmshReader, MshFile) {
  const Mesh mesh = load_mesh(data_dir / "square.msh");
  EXPECT_EQ(mesh.patch_names(), (std::vector<std::string>{"bottom", "right", "top", "left"}));
  expect_consistent_addressing(mesh);
  expect_closed_cells(mesh);
  EXPECT_NEAR(total_volume(mesh), 1.0, 1e-14);  // the unit square
  // The same mesh meshed from its .geo (Gmsh is deterministic).
  const Mesh from_geo = load_mesh(data_dir / "square.geo");
  EXPECT_EQ(from_geo.n_cells(), mesh.n_cells());
}

TEST(GmshReader, MixedTrianglesAndQuadrangles) {
  const Mesh mesh = load_mesh(data_dir / "mixed.geo");
  int triangles = 0, quadrangles = 0;
  for (int c = 0; c < mesh.n_cells(); ++c) {
    const auto n = mesh.nodes_of_cell(c).size();
    triangles += n == 3;
    quadrangles += n == 4;
  }
  EXPECT_GT(triangles, 0);
  EXPECT_GT(quadrangles, 0);
  EXPECT_EQ(triangles + quadrangles, mesh.n_cells());
  expect_consistent_addressing(mesh);
  expect_closed_cells(mesh);
  EXPECT_NEAR(total_volume(mesh), 2.0, 1e-14);  // two unit squares
  // Euler's formula without holes: V - E + F = 1.
  EXPECT_EQ(mesh.n_points() - mesh.n_faces() + mesh.n_cells(), 1);
}

TEST(GmshReader, MissingFile) {
  EXPECT_THAT(input_error([] { (void)load_mesh(data_dir / "nowhere.geo"); }),
              HasSubstr("nowhere.geo: mesh file does not exist"));
}

TEST(GmshReader, WrongExtension) {
  EXPECT_THAT(input_error([] { (void)load_mesh(data_dir / "square.stl"); }),
              HasSubstr("unsupported mesh file type '.stl'"));
}

TEST(GmshReader, ParametersOnAMshFile) {
  EXPECT_THAT(input_error([] {
                (void)load_mesh(data_dir / "square.msh", {{"h", 0.1}});
              }),
              HasSubstr("apply to .geo files only"));
}

TEST(GmshReader, UnnamedPhysicalCurve) {
  for (const char* name : {"unnamed_curve.geo", "unnamed_curve.msh"}) {
    const std::string message = input_error([&] { (void)load_mesh(data_dir / name); });
    EXPECT_THAT(message, HasSubstr(name));
    EXPECT_THAT(message, HasSubstr("physical curve 7 has no name"));
  }
}

TEST(GmshReader, CurveInNoPhysicalGroup) {
  // The left side x = 0 of the unit square is in no group; Gmsh's 0.25 size gives 4 edges.
  const std::string message = input_error([] { (void)load_mesh(data_dir / "missing_curve.geo"); });
  EXPECT_THAT(message, HasSubstr("missing_curve.geo: boundary face at (0, "));
  EXPECT_THAT(message, HasSubstr("belongs to no physical group"));
  EXPECT_THAT(message, HasSubstr("Physical Curve(\"inlet\")"));
}

TEST(GmshReader, SecondOrderElements) {
  EXPECT_THAT(input_error([] { (void)load_mesh(data_dir / "second_order.geo"); }),
              HasSubstr("second-order elements are not supported"));
}

TEST(GmshReader, SyntaxErrorThenAGoodFile) {
  const std::string message = input_error([] { (void)load_mesh(data_dir / "syntax_error.geo"); });
  EXPECT_THAT(message, HasSubstr("syntax_error.geo"));
  EXPECT_THAT(message, HasSubstr("line 3: syntax error"));  // Gmsh's own message
  // A parse error must not break Gmsh's parser for the next file of the process.
  EXPECT_NO_THROW((void)load_mesh(data_dir / "square.geo"));
}

// A damaged .msh (found by tests/fuzz/fuzz_mesh_reader.cpp) on which Gmsh 4.8's MSH 2.2 reader
// throws std::bad_array_new_length instead of logging an error: an InputError naming the file,
// not an unexpected failure, and Gmsh still reads the next file.
TEST(GmshReader, StandardExceptionFromGmshIsAnInputError) {
  const std::string message = input_error([] { (void)load_mesh(data_dir / "gmsh_throws.msh"); });
  EXPECT_THAT(message, HasSubstr("gmsh_throws.msh: Gmsh failed to read the file"));
  EXPECT_THAT(message, HasSubstr("Gmsh stopped with std::bad_array_new_length"));
  EXPECT_NO_THROW((void)load_mesh(data_dir / "square.msh"));
}

// Damaged .msh files on which Gmsh 4.8's own MSH reader crashes (tests/fuzz/gmsh_crashes/,
// found by tests/fuzz/fuzz_mesh_reader.cpp): Gmsh runs in a child process, so the crash is an
// InputError naming the file and the signal, this process goes on, and the next file reads.
TEST(GmshReader, CrashInsideGmshIsAnInputError) {
  const std::filesystem::path crashes = source_dir / "tests/fuzz/gmsh_crashes";
  for (const auto& [name, signal] :
       {std::pair{"bad_free.msh", "SIGABRT"}, std::pair{"duplicate_node_segv.msh", "SIGSEGV"}}) {
    const std::string message = input_error([&] { (void)load_mesh(crashes / name); });
    EXPECT_THAT(message, HasSubstr((crashes / name).string() + ": Gmsh failed to read the file"));
    EXPECT_THAT(message, HasSubstr("the file is likely damaged, or not a mesh Gmsh can read"));
#if defined(__SANITIZE_ADDRESS__)
    // Under AddressSanitizer the child's sanitizer catches the bad free first, reports it and
    // exits with its own status; the segfault still kills the child (its fatal signals are
    // reset to their defaults).
    if (std::string(signal) == "SIGABRT") {
      EXPECT_THAT(message, HasSubstr("(a sanitizer report, above)"));
      continue;
    }
#endif
    EXPECT_THAT(message,
                HasSubstr(std::string("Gmsh crashed (its process was killed by ") + signal))
        << "Gmsh 4.8.4 dies by this signal on the file (README.md there); a newer Gmsh may not";
  }
  EXPECT_NO_THROW((void)load_mesh(data_dir / "square.msh"));
}

// The calling process may have other threads (the tests' OpenMP pool, a logger): the child has
// only the calling thread. One that allocates all the while must not leave the child's allocator
// locked (glibc's fork takes and resets the malloc locks).
TEST(GmshReader, ReadsWhileAnotherThreadAllocates) {
  std::atomic<bool> done = false;
  std::thread busy([&] {
    while (!done) {
      std::vector<std::vector<double>> v(64);
      for (auto& x : v) x.resize(1000);
    }
  });
  for (int i = 0; i < 5; ++i) {
    const Mesh m = load_mesh(data_dir / "square.geo");
    EXPECT_GT(m.n_cells(), 0);
  }
  done = true;
  busy.join();
}

}  // namespace
}  // namespace ember::mesh
