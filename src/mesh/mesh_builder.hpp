// Building a Mesh from cells given as node lists plus named groups of boundary edges: the part
// of mesh reading that knows nothing of Gmsh, so tests and other modules can make meshes too.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/vec.hpp"
#include "mesh/mesh.hpp"

namespace ember::mesh {

// A named set of boundary edges (a Gmsh physical curve); edge direction does not matter.
struct BoundaryGroup {
  std::string name;
  std::vector<std::array<int, 2>> edges;  // point indices
};

struct MeshInput {
  std::vector<Vec3> points;  // z = 0
  // Cells as CSR node lists, triangles and quadrilaterals (any polygon), either orientation.
  std::vector<int> cell_node_offsets{0};
  std::vector<int> cell_nodes;
  // Patches in this order; groups with the same name are merged. Every boundary edge must be in
  // exactly one group.
  std::vector<BoundaryGroup> boundary;
  std::string source;  // file name for error messages

  void add_cell(std::initializer_list<int> nodes);
};

// Renumbers the points and cells of `input` in an order that depends on their coordinates only:
// along a Morton (Z-order) curve over the bounding box, points by position and cells by the mean
// of their nodes, ties by the coordinates; each cell's node list starts at its lowest point, and
// each patch's edges go in the order of their points. Gmsh numbers some elements (its boundary
// layers) in an order that follows memory addresses, which differ from process to process:
// without this, the same .geo gave its cells in other orders, and a checkpoint's gas state,
// stored by cell, went to other cells on resume. The curve keeps neighbours near in memory.
// InputError (prefixed with `source`) if a cell names a missing point or a point is not finite.
void canonical_order(MeshInput& input);

// Orients cells counter-clockwise, drops unreferenced points, builds the face addressing and the
// geometry. InputError (prefixed with `source`) for: degenerate cells (zero area, repeated node),
// self-intersecting or non-convex polygons, edges shared by more than two cells, overlapping
// cells, a boundary edge in no group or in two groups, a group edge that is not on the boundary.
[[nodiscard]] Mesh build_mesh(MeshInput input);

// Fills the geometry arrays of a mesh whose topology is complete (build_mesh calls it).
void compute_geometry(Mesh& mesh);

// A width x height rectangle with its lower-left corner at `origin`, nx x ny quadrilaterals;
// patches "bottom", "right", "top", "left" in this order. For tests and verification cases.
[[nodiscard]] Mesh make_rectangle_mesh(int nx, int ny, double width, double height,
                                       Vec2 origin = {});

}  // namespace ember::mesh
