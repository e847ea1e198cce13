// The face-addressed finite-volume mesh (OpenFOAM's "polyMesh" addressing, in 2D a face is an
// edge): owner for every face, neighbour for internal faces only, internal faces first in
// upper-triangular order, then the boundary faces grouped by named patch. Geometry is
// precomputed once. Points are Vec3 (z = 0 in 2D) so that 3D cells need no new data structure.
//
// Conventions (docs/mesh.md):
// - cell nodes counter-clockwise seen from +z; face k of a cell joins its nodes k and k+1;
// - face nodes are in the order the owner walks them counter-clockwise, so the face area vector
//   (dy, -dx) points out of the owner (into the neighbour, out of the domain on a boundary);
// - in 2D, "volume" is the cell area [m^2] and "area" the edge length [m], both per unit depth:
//   the coupling multiplies by the depth it wants (d_p for the void fraction, Eq. 20).
//
// Limitations: 2D only so far (dimension == 2); build_mesh() refuses dimension 3.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/vec.hpp"

namespace ember::mesh {

// A named group of boundary faces: faces [start, start + size).
struct Patch {
  std::string name;
  int start = 0;
  int size = 0;

  [[nodiscard]] int end() const { return start + size; }
};

struct BoundingBox {
  Vec3 min;
  Vec3 max;
};

// Boundary faces of one or more patches as wall line segments with unique end points, the form
// the DEM walls take: vertices shared by segments (also across patches, e.g. a bed corner) appear
// once, with the list of segments that meet there.
struct WallSegments {
  std::vector<Vec2> vertices;
  std::vector<int> vertex_points;            // mesh point index of each vertex
  std::vector<std::array<int, 2>> segments;  // vertex indices, in face-node order
  std::vector<int> segment_faces;            // mesh face of each segment
  std::vector<int> segment_patches;          // patch index (into Mesh::patches) of each
  std::vector<int> vertex_segment_offsets;   // CSR: segments incident to vertex v are
  std::vector<int> vertex_segments;          // vertex_segments[offsets[v] .. offsets[v+1])

  [[nodiscard]] std::span<const int> segments_of_vertex(int v) const {
    return {vertex_segments.data() + vertex_segment_offsets[v],
            vertex_segments.data() + vertex_segment_offsets[v + 1]};
  }
};

// Plain data, filled by build_mesh() (mesh_builder.hpp) or load_mesh() (gmsh_reader.hpp); treat
// as read-only afterwards: the geometry arrays are derived from the topology.
struct Mesh {
  int dimension = 2;
  std::vector<Vec3> points;

  // Cells: CSR node lists (triangles and quadrilaterals mixed), counter-clockwise.
  std::vector<int> cell_node_offsets;  // size n_cells() + 1
  std::vector<int> cell_nodes;

  // Faces: CSR node lists (2 nodes in 2D).
  std::vector<int> face_node_offsets;  // size n_faces() + 1
  std::vector<int> face_nodes;
  std::vector<int> owner;      // every face
  std::vector<int> neighbour;  // internal faces only; owner < neighbour

  // Cell-to-face CSR lists; in 2D the k-th face of a cell joins its nodes k and k+1.
  std::vector<int> cell_face_offsets;  // size n_cells() + 1
  std::vector<int> cell_faces;

  std::vector<Patch> patches;  // in order; they tile [n_internal_faces(), n_faces())

  // Geometry.
  std::vector<Vec3> cell_centres;       // centroids
  std::vector<double> cell_volumes;     // area in 2D [m^2 per m depth]
  std::vector<Vec3> face_centres;       // edge midpoints in 2D
  std::vector<Vec3> face_area_vectors;  // |S| n, n out of the owner [m per m depth in 2D]
  std::vector<double> face_areas;       // |S|
  // Owner centre to face centre: |x_f - x_P| (every face).
  std::vector<double> face_owner_distances;
  // Face centre to neighbour centre: |x_N - x_f| (internal faces only).
  std::vector<double> face_neighbour_distances;
  // x_N - x_P for internal faces, x_f - x_P for boundary faces (every face).
  std::vector<Vec3> face_deltas;
  // Linear interpolation weight of the owner, phi_f = w phi_P + (1 - w) phi_N, from the
  // distances normal to the face (OpenFOAM's surfaceInterpolation::weights); 1 on boundaries.
  std::vector<double> face_weights;

  BoundingBox bounds;
  std::string source;  // the file it came from, for messages

  [[nodiscard]] int n_points() const { return static_cast<int>(points.size()); }
  [[nodiscard]] int n_cells() const { return static_cast<int>(cell_node_offsets.size()) - 1; }
  [[nodiscard]] int n_faces() const { return static_cast<int>(owner.size()); }
  [[nodiscard]] int n_internal_faces() const { return static_cast<int>(neighbour.size()); }
  [[nodiscard]] int n_boundary_faces() const { return n_faces() - n_internal_faces(); }
  [[nodiscard]] bool is_internal(int face) const { return face < n_internal_faces(); }

  [[nodiscard]] std::span<const int> nodes_of_cell(int cell) const {
    return {cell_nodes.data() + cell_node_offsets[cell],
            cell_nodes.data() + cell_node_offsets[cell + 1]};
  }
  [[nodiscard]] std::span<const int> faces_of_cell(int cell) const {
    return {cell_faces.data() + cell_face_offsets[cell],
            cell_faces.data() + cell_face_offsets[cell + 1]};
  }
  [[nodiscard]] std::span<const int> nodes_of_face(int face) const {
    return {face_nodes.data() + face_node_offsets[face],
            face_nodes.data() + face_node_offsets[face + 1]};
  }

  // The patch called `name`; InputError listing the available names if there is none.
  [[nodiscard]] const Patch& patch(std::string_view name) const;
  // Its index in `patches`, or -1.
  [[nodiscard]] int find_patch(std::string_view name) const;
  [[nodiscard]] bool has_patch(std::string_view name) const { return find_patch(name) >= 0; }
  // Index of the patch holding boundary face `face`; -1 for an internal face.
  [[nodiscard]] int patch_of_face(int face) const;
  [[nodiscard]] std::vector<std::string> patch_names() const;

  // The patch's faces as point-index pairs into `points` (its face_nodes), in face order; the
  // domain lies to the left of each segment (walked from end 0 to end 1).
  [[nodiscard]] std::vector<std::array<int, 2>> patch_segment_nodes(std::string_view name) const;
  // The same as coordinates.
  [[nodiscard]] std::vector<std::array<Vec2, 2>> patch_segments(std::string_view name) const;
  // The faces of the named patches as segments with unique vertices and their incidence.
  [[nodiscard]] WallSegments wall_segments(std::span<const std::string> patch_names) const;

  [[nodiscard]] const BoundingBox& bounding_box() const { return bounds; }
};

// A 64-bit hash (FNV-1a) of the mesh's numbering and geometry: the points' coordinates in order,
// the cells' node lists, each face's nodes, owner and neighbour. Checkpoints store it beside the
// gas state, which is stored by cell and by face: a resume on a mesh numbered otherwise (another
// .geo, other parameters, an ember before canonical_order) is refused instead of mixing cells.
[[nodiscard]] std::int64_t mesh_fingerprint(const Mesh& mesh);

}  // namespace ember::mesh
