// libFuzzer target for ember's own mesh checks, without Gmsh: the bytes are decoded into a
// MeshInput (points on a small integer grid, cells and boundary groups as node lists, indices
// that may be out of range) and given to build_mesh, which must refuse with ember::InputError or
// return a mesh that keeps the invariants of mesh.hpp. The mesh reader's target
// (fuzz_mesh_reader) runs at a few dozen inputs a second because each opens and closes a Gmsh
// session; this one runs thousands and reaches the builder's checks from inputs Gmsh would never
// write (overlaps, non-convex cells, edges in two patches).
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.hpp"
#include "mesh/mesh_builder.hpp"
#include "mesh/mesh_quality.hpp"

namespace {

using ember::mesh::Mesh;

[[noreturn]] void broken(const char* what, int index) {
  std::fprintf(stderr, "build_mesh returned a mesh that breaks an invariant: %s (%d)\n", what,
               index);
  std::abort();
}

// The invariants of mesh.hpp (tests/unit/mesh/mesh_checks.hpp checks the same in the tests).
void check_invariants(const Mesh& m) {
  const int n_cells = m.n_cells();
  if (n_cells <= 0) broken("no cells", n_cells);
  for (int c = 0; c < n_cells; ++c) {
    if (!(m.cell_volumes[c] > 0.0)) broken("cell volume not positive", c);
  }
  for (int f = 0; f < m.n_faces(); ++f) {
    if (m.owner[f] < 0 || m.owner[f] >= n_cells) broken("owner out of range", f);
    if (m.is_internal(f) && (m.neighbour[f] <= m.owner[f] || m.neighbour[f] >= n_cells)) {
      broken("neighbour not above its owner", f);
    }
    if (!(m.face_areas[f] > 0.0)) broken("face area not positive", f);
  }
  int next = m.n_internal_faces();
  for (const auto& patch : m.patches) {
    if (patch.start != next || patch.size < 0) broken("patches do not tile the boundary", next);
    next = patch.end();
  }
  if (next != m.n_faces()) broken("patches do not end at the last face", next);
  // Closed cells: the outward area vectors sum to zero (divergence theorem).
  for (int c = 0; c < n_cells; ++c) {
    double sx = 0, sy = 0, perimeter = 0;
    for (const int f : m.faces_of_cell(c)) {
      const double sign = m.owner[f] == c ? 1.0 : -1.0;
      sx += sign * m.face_area_vectors[f][0];
      sy += sign * m.face_area_vectors[f][1];
      perimeter += m.face_areas[f];
    }
    if (std::hypot(sx, sy) > 1e-9 * perimeter) broken("cell not closed", c);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  ember::mesh::MeshInput input;
  input.source = "fuzz";
  const int n_points = in.ConsumeIntegralInRange(1, 24);
  for (int i = 0; i < n_points; ++i) {
    // A 16 x 16 grid, a quarter unit apart: coincident, collinear and crossing cells are common.
    const double x = 0.25 * in.ConsumeIntegralInRange(0, 15);
    const double y = 0.25 * in.ConsumeIntegralInRange(0, 15);
    input.points.push_back(ember::Vec3{{x, y, 0.0}});
  }
  // Indices mostly valid, sometimes one past the end or negative.
  const auto index = [&] { return in.ConsumeIntegralInRange(-1, n_points); };
  const int n_cells = in.ConsumeIntegralInRange(0, 12);
  for (int c = 0; c < n_cells; ++c) {
    const int n = in.ConsumeIntegralInRange(3, 5);
    for (int k = 0; k < n; ++k) input.cell_nodes.push_back(index());
    input.cell_node_offsets.push_back(static_cast<int>(input.cell_nodes.size()));
  }
  const int n_groups = in.ConsumeIntegralInRange(0, 4);
  for (int g = 0; g < n_groups; ++g) {
    ember::mesh::BoundaryGroup group;
    group.name = std::string(1, static_cast<char>('a' + in.ConsumeIntegralInRange(0, 2)));
    const int n_edges = in.ConsumeIntegralInRange(0, 16);
    for (int e = 0; e < n_edges; ++e) group.edges.push_back({index(), index()});
    input.boundary.push_back(std::move(group));
  }
  try {
    const Mesh mesh = ember::mesh::build_mesh(std::move(input));
    check_invariants(mesh);
    (void)ember::mesh::mesh_quality(mesh);
  } catch (const ember::InputError&) {
    // refused with a message: the expected outcome for a bad mesh
  }
  return 0;
}
