#include "mesh/mesh_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

#include "core/error.hpp"

namespace ember::mesh {

namespace {

// Cells whose area is below this fraction of their longest edge squared count as degenerate (an
// equilateral triangle has 0.43); round-off in a sound cell is ~1e-16 of it.
constexpr double degenerate_area_ratio = 1e-10;

std::string where(const Vec3& p) { return fmt::format("({:.6g}, {:.6g})", p[0], p[1]); }

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

// One cell's walk along one of its edges, from node a to node b (counter-clockwise).
struct HalfEdge {
  std::uint64_t key;
  int cell;
  int local;  // edge k of the cell joins its nodes k and k+1
  int a;
  int b;
};

Vec3 midpoint(const Vec3& p, const Vec3& q) { return 0.5 * (p + q); }

// Twice the signed area of the polygon (shoelace), relative to its first node for round-off.
double twice_signed_area(const std::vector<Vec3>& points, std::span<const int> nodes) {
  const Vec3& o = points[nodes[0]];
  double a2 = 0.0;
  for (std::size_t k = 1; k + 1 < nodes.size(); ++k) {
    const Vec3 p = points[nodes[k]] - o;
    const Vec3 q = points[nodes[k + 1]] - o;
    a2 += p[0] * q[1] - p[1] * q[0];
  }
  return a2;
}

// Checks one cell and turns it counter-clockwise in place.
void orient_cell(const std::vector<Vec3>& points, std::span<int> nodes, const std::string& src) {
  const std::size_t n = nodes.size();
  Vec3 centre{};
  for (int v : nodes) centre += points[v];
  centre *= 1.0 / static_cast<double>(n);
  double longest2 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const int a = nodes[k];
    const int b = nodes[(k + 1) % n];
    if (a == b) {
      throw InputError(
          fmt::format("{}: degenerate cell at {}: node {} repeated", src, where(centre), a));
    }
    const Vec3 d = points[b] - points[a];
    longest2 = std::max(longest2, dot(d, d));
  }
  // Two nodes at one place (duplicate nodes a mesher did not merge) make an edge of no length:
  // a face with no area and no normal, which the area test below misses when the other nodes
  // span an area (found by tests/fuzz/fuzz_mesh_builder.cpp).
  for (std::size_t k = 0; k < n; ++k) {
    const int a = nodes[k];
    const int b = nodes[(k + 1) % n];
    const Vec3 d = points[b] - points[a];
    if (dot(d, d) <= degenerate_area_ratio * degenerate_area_ratio * longest2) {
      throw InputError(fmt::format(
          "{}: degenerate cell at {}: nodes {} and {} are both at {} (duplicate nodes?)", src,
          where(centre), a, b, where(points[a])));
    }
  }
  const double a2 = twice_signed_area(points, nodes);
  if (std::abs(a2) <= 2.0 * degenerate_area_ratio * longest2) {
    throw InputError(fmt::format("{}: degenerate cell at {}: zero area", src, where(centre)));
  }
  // Gmsh numbers elements by the orientation of their surface: clockwise when its normal is -z.
  if (a2 < 0.0) std::reverse(nodes.begin(), nodes.end());
  // Every corner must turn left, else the polygon is tangled (a bow-tie quadrilateral) or
  // re-entrant: the centroid and face normals of the finite-volume method would be wrong.
  if (n > 3) {
    for (std::size_t k = 0; k < n; ++k) {
      const Vec3 e0 = points[nodes[(k + 1) % n]] - points[nodes[k]];
      const Vec3 e1 = points[nodes[(k + 2) % n]] - points[nodes[(k + 1) % n]];
      const double turn = e0[0] * e1[1] - e0[1] * e1[0];
      if (turn < -degenerate_area_ratio * longest2) {
        throw InputError(fmt::format(
            "{}: cell at {} is inside-out or not convex (its corner at {} turns the wrong way)",
            src, where(centre), where(points[nodes[(k + 1) % n]])));
      }
    }
  }
}

}  // namespace

void MeshInput::add_cell(std::initializer_list<int> nodes) {
  cell_nodes.insert(cell_nodes.end(), nodes.begin(), nodes.end());
  cell_node_offsets.push_back(static_cast<int>(cell_nodes.size()));
}

namespace {
// Every node a cell names exists (canonical_order and build_mesh index points by them).
void check_cell_nodes(const MeshInput& input, const std::string& src) {
  for (int v : input.cell_nodes) {
    if (v < 0 || static_cast<std::size_t>(v) >= input.points.size()) {
      throw InputError(fmt::format("{}: a cell refers to node {}, which does not exist", src, v));
    }
  }
}

// The Morton key of (x, y) in the box [lo, hi]: 21 bits a coordinate, interleaved.
std::uint64_t morton_key(double x, double y, const Vec2& lo, const Vec2& span) {
  constexpr double kLevels = 2097151.0;  // 2^21 - 1
  const auto quantise = [&](double v, int d) {
    const double t = span[d] > 0 ? (v - lo[d]) / span[d] : 0.0;
    return static_cast<std::uint64_t>(std::clamp(t, 0.0, 1.0) * kLevels);
  };
  const auto spread = [](std::uint64_t v) {  // bit k to bit 2k
    v &= 0x1fffffULL;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  return spread(quantise(x, 0)) | spread(quantise(y, 1)) << 1;
}

// The permutation that sorts the items by (Morton key, y, x): order[k] is the old index of the
// k-th item.
std::vector<int> curve_order(const std::vector<Vec2>& at) {
  Vec2 lo{{INFINITY, INFINITY}}, hi{{-INFINITY, -INFINITY}};
  for (const Vec2& q : at) {
    for (int d = 0; d < 2; ++d) {
      lo[d] = std::min(lo[d], q[d]);
      hi[d] = std::max(hi[d], q[d]);
    }
  }
  const Vec2 span = hi - lo;
  std::vector<std::uint64_t> key(at.size());
  for (std::size_t i = 0; i < at.size(); ++i) key[i] = morton_key(at[i][0], at[i][1], lo, span);
  std::vector<int> order(at.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
    if (key[ia] != key[ib]) return key[ia] < key[ib];
    if (at[ia][1] != at[ib][1]) return at[ia][1] < at[ib][1];
    if (at[ia][0] != at[ib][0]) return at[ia][0] < at[ib][0];
    return a < b;  // the same place: two points that coincide (build_mesh rejects such cells)
  });
  return order;
}
}  // namespace

void canonical_order(MeshInput& input) {
  const std::string src = input.source.empty() ? "mesh" : input.source;
  const std::size_t np = input.points.size();
  check_cell_nodes(input, src);
  // Points (finite: the order below compares coordinates).
  for (std::size_t v = 0; v < np; ++v) {
    const Vec3& q = input.points[v];
    if (!std::isfinite(q[0]) || !std::isfinite(q[1])) {
      throw InputError(fmt::format("{}: node {} is at ({}, {}); coordinates must be finite", src, v,
                                   q[0], q[1]));
    }
  }
  std::vector<Vec2> at(np);
  for (std::size_t v = 0; v < np; ++v) at[v] = {{input.points[v][0], input.points[v][1]}};
  const std::vector<int> point_order = curve_order(at);
  std::vector<int> new_point(np);
  std::vector<Vec3> points(np);
  for (std::size_t k = 0; k < np; ++k) {
    const auto old = static_cast<std::size_t>(point_order[k]);
    new_point[old] = static_cast<int>(k);
    points[k] = input.points[old];
  }
  input.points.swap(points);
  for (int& v : input.cell_nodes) v = new_point[static_cast<std::size_t>(v)];
  // Patch edges (their order is the faces' order in the patch): each from its lower point, in
  // the order of their points.
  for (BoundaryGroup& g : input.boundary) {
    for (auto& e : g.edges) {
      for (int& v : e) {
        if (v >= 0 && static_cast<std::size_t>(v) < np) v = new_point[static_cast<std::size_t>(v)];
      }
      if (e[1] < e[0]) std::swap(e[0], e[1]);
    }
    std::sort(g.edges.begin(), g.edges.end());
  }
  // Cells, by the mean of their nodes.
  const std::size_t nc = input.cell_node_offsets.size() - 1;
  std::vector<Vec2> centre(nc, Vec2{});
  for (std::size_t c = 0; c < nc; ++c) {
    const int begin = input.cell_node_offsets[c], end = input.cell_node_offsets[c + 1];
    for (int k = begin; k < end; ++k) {
      const Vec3& q = input.points[static_cast<std::size_t>(input.cell_nodes[k])];
      centre[c] += Vec2{{q[0], q[1]}};
    }
    if (end > begin) centre[c] = (1.0 / (end - begin)) * centre[c];
  }
  const std::vector<int> cell_order = curve_order(centre);
  std::vector<int> offsets{0}, nodes;
  nodes.reserve(input.cell_nodes.size());
  for (int old : cell_order) {
    const int begin = input.cell_node_offsets[old], end = input.cell_node_offsets[old + 1];
    // The same cycle, from its lowest point.
    const int first = static_cast<int>(
        std::min_element(input.cell_nodes.begin() + begin, input.cell_nodes.begin() + end) -
        input.cell_nodes.begin());
    const int n = end - begin;
    for (int k = 0; k < n; ++k) {
      const int from = begin + (first - begin + k) % n;
      nodes.push_back(input.cell_nodes[static_cast<std::size_t>(from)]);
    }
    offsets.push_back(static_cast<int>(nodes.size()));
  }
  input.cell_node_offsets.swap(offsets);
  input.cell_nodes.swap(nodes);
}

Mesh build_mesh(MeshInput input) {
  const std::string src = input.source.empty() ? "mesh" : input.source;
  const int n_cells = static_cast<int>(input.cell_node_offsets.size()) - 1;
  if (n_cells <= 0) throw InputError(fmt::format("{}: the mesh has no cells", src));
  const int n_input_points = static_cast<int>(input.points.size());
  check_cell_nodes(input, src);
  for (int c = 0; c < n_cells; ++c) {
    const int begin = input.cell_node_offsets[c];
    const int end = input.cell_node_offsets[c + 1];
    if (end - begin < 3) {
      throw InputError(
          fmt::format("{}: cell {} has {} nodes; at least 3 needed", src, c, end - begin));
    }
    orient_cell(
        input.points,
        std::span<int>(input.cell_nodes.data() + begin, static_cast<std::size_t>(end - begin)),
        src);
  }

  // Drop the points no cell uses (the tube centre of a .geo, say), keeping their order.
  std::vector<int> new_index(input.points.size(), -1);
  for (int v : input.cell_nodes) new_index[static_cast<std::size_t>(v)] = 0;
  Mesh mesh;
  mesh.source = input.source;
  for (std::size_t v = 0; v < input.points.size(); ++v) {
    if (new_index[v] < 0) continue;
    new_index[v] = static_cast<int>(mesh.points.size());
    mesh.points.push_back(input.points[v]);
  }
  for (int& v : input.cell_nodes) v = new_index[static_cast<std::size_t>(v)];
  mesh.cell_node_offsets = std::move(input.cell_node_offsets);
  mesh.cell_nodes = std::move(input.cell_nodes);

  // Half-edges sorted by edge: a pair is an internal face, a single one a boundary face.
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(mesh.cell_nodes.size());
  for (int c = 0; c < n_cells; ++c) {
    const auto nodes = mesh.nodes_of_cell(c);
    const int n = static_cast<int>(nodes.size());
    for (int k = 0; k < n; ++k) {
      const int a = nodes[k];
      const int b = nodes[(k + 1) % n];
      half_edges.push_back({edge_key(a, b), c, k, a, b});
    }
  }
  std::sort(half_edges.begin(), half_edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.key != y.key ? x.key < y.key : x.cell < y.cell;
  });

  struct InternalFace {
    std::size_t first;  // half-edges [first, first + 2): owner's, neighbour's
  };
  std::vector<InternalFace> internal;
  std::vector<std::size_t> boundary;  // half-edge index of each boundary edge
  std::unordered_map<std::uint64_t, std::size_t> boundary_of_key;
  for (std::size_t i = 0; i < half_edges.size();) {
    std::size_t j = i + 1;
    while (j < half_edges.size() && half_edges[j].key == half_edges[i].key) ++j;
    const HalfEdge& h = half_edges[i];
    const Vec3 at = midpoint(mesh.points[h.a], mesh.points[h.b]);
    if (j - i > 2) {
      throw InputError(fmt::format("{}: the edge at {} is shared by {} cells; at most 2 allowed",
                                   src, where(at), j - i));
    }
    if (j - i == 2) {
      if (half_edges[i].cell == half_edges[i + 1].cell || half_edges[i].a == half_edges[i + 1].a) {
        throw InputError(fmt::format(
            "{}: the cells on both sides of the edge at {} overlap (they walk it the same way)",
            src, where(at)));
      }
      internal.push_back({i});
    } else {
      boundary_of_key.emplace(h.key, boundary.size());
      boundary.push_back(i);
    }
    i = j;
  }

  // Internal faces in upper-triangular order: by owner, then neighbour (owner < neighbour since
  // the pair is sorted by cell), as OpenFOAM's solvers and matrix assembly expect.
  std::sort(internal.begin(), internal.end(), [&](const InternalFace& x, const InternalFace& y) {
    const HalfEdge& a = half_edges[x.first];
    const HalfEdge& b = half_edges[y.first];
    if (a.cell != b.cell) return a.cell < b.cell;
    return half_edges[x.first + 1].cell < half_edges[y.first + 1].cell;
  });

  // Boundary edges into patches, in group order and, within a group, in the given edge order
  // (Gmsh's: along each curve).
  std::vector<int> patch_of_boundary(boundary.size(), -1);
  std::vector<std::vector<std::size_t>> patch_edges;
  for (const BoundaryGroup& group : input.boundary) {
    auto found = std::find_if(mesh.patches.begin(), mesh.patches.end(),
                              [&](const Patch& p) { return p.name == group.name; });
    if (found == mesh.patches.end()) {
      mesh.patches.push_back({group.name, 0, 0});
      patch_edges.emplace_back();
      found = mesh.patches.end() - 1;
    }
    const int p = static_cast<int>(found - mesh.patches.begin());
    for (const auto& [a0, b0] : group.edges) {
      if (a0 < 0 || a0 >= n_input_points || b0 < 0 || b0 >= n_input_points) {
        throw InputError(fmt::format("{}: boundary '{}' refers to node {}, which does not exist",
                                     src, group.name, std::max(a0, b0)));
      }
      const Vec3 at = midpoint(input.points[a0], input.points[b0]);
      const int a = new_index[static_cast<std::size_t>(a0)];
      const int b = new_index[static_cast<std::size_t>(b0)];
      const auto it =
          (a < 0 || b < 0) ? boundary_of_key.end() : boundary_of_key.find(edge_key(a, b));
      if (it == boundary_of_key.end()) {
        throw InputError(fmt::format(
            "{}: the edge at {} of boundary '{}' is not on the boundary of the cells (a curve "
            "inside the domain, or one of no surface); patches must lie on the boundary",
            src, where(at), group.name));
      }
      int& owner_patch = patch_of_boundary[it->second];
      if (owner_patch == p) continue;  // listed twice in one group
      if (owner_patch >= 0) {
        throw InputError(fmt::format(
            "{}: boundary face at {} belongs to both '{}' and '{}'; put every boundary curve in "
            "exactly one physical group",
            src, where(at), mesh.patches[static_cast<std::size_t>(owner_patch)].name, group.name));
      }
      owner_patch = p;
      patch_edges[static_cast<std::size_t>(p)].push_back(it->second);
    }
  }
  for (std::size_t e = 0; e < boundary.size(); ++e) {
    if (patch_of_boundary[e] >= 0) continue;
    const auto missing = std::count(patch_of_boundary.begin(), patch_of_boundary.end(), -1);
    const HalfEdge& h = half_edges[boundary[e]];
    throw InputError(fmt::format(
        "{}: boundary face at {} belongs to no physical group{}; name every boundary curve "
        "(Physical Curve(\"inlet\") = {{...}})",
        src, where(midpoint(mesh.points[h.a], mesh.points[h.b])),
        missing > 1 ? fmt::format(" (nor do {} other boundary faces)", missing - 1) : ""));
  }

  // Faces: internal, then each patch's. Face nodes in the owner's counter-clockwise order.
  const std::size_t n_faces = internal.size() + boundary.size();
  mesh.face_node_offsets.reserve(n_faces + 1);
  mesh.face_node_offsets.push_back(0);
  mesh.face_nodes.reserve(2 * n_faces);
  mesh.owner.reserve(n_faces);
  mesh.neighbour.reserve(internal.size());
  mesh.cell_face_offsets = mesh.cell_node_offsets;  // in 2D a cell has as many faces as nodes
  mesh.cell_faces.assign(mesh.cell_nodes.size(), -1);
  auto add_face = [&](const HalfEdge& own) {
    const int f = mesh.n_faces();
    mesh.face_nodes.push_back(own.a);
    mesh.face_nodes.push_back(own.b);
    mesh.face_node_offsets.push_back(static_cast<int>(mesh.face_nodes.size()));
    mesh.owner.push_back(own.cell);
    mesh.cell_faces[static_cast<std::size_t>(mesh.cell_face_offsets[own.cell]) +
                    static_cast<std::size_t>(own.local)] = f;
    return f;
  };
  for (const InternalFace& face : internal) {
    const HalfEdge& own = half_edges[face.first];
    const HalfEdge& nei = half_edges[face.first + 1];
    const int f = add_face(own);
    mesh.neighbour.push_back(nei.cell);
    mesh.cell_faces[static_cast<std::size_t>(mesh.cell_face_offsets[nei.cell]) +
                    static_cast<std::size_t>(nei.local)] = f;
  }
  for (std::size_t p = 0; p < mesh.patches.size(); ++p) {
    mesh.patches[p].start = mesh.n_faces();
    mesh.patches[p].size = static_cast<int>(patch_edges[p].size());
    for (std::size_t e : patch_edges[p]) add_face(half_edges[boundary[e]]);
  }

  compute_geometry(mesh);
  return mesh;
}

void compute_geometry(Mesh& mesh) {
  if (mesh.dimension != 2) {
    throw Error(fmt::format("{}: only 2D meshes are supported so far (dimension {})",
                            mesh.source.empty() ? "mesh" : mesh.source, mesh.dimension));
  }
  const int n_cells = mesh.n_cells();
  const int n_faces = mesh.n_faces();
  const int n_internal = mesh.n_internal_faces();
  const auto& x = mesh.points;

  // Polygon centroid and area (shoelace), relative to the first node against round-off.
  mesh.cell_centres.assign(static_cast<std::size_t>(n_cells), Vec3{});
  mesh.cell_volumes.assign(static_cast<std::size_t>(n_cells), 0.0);
  for (int c = 0; c < n_cells; ++c) {
    const auto nodes = mesh.nodes_of_cell(c);
    const Vec3& o = x[nodes[0]];
    double a2 = 0.0;
    Vec3 moment{};
    for (std::size_t k = 1; k + 1 < nodes.size(); ++k) {
      const Vec3 p = x[nodes[k]] - o;
      const Vec3 q = x[nodes[k + 1]] - o;
      const double t = p[0] * q[1] - p[1] * q[0];
      a2 += t;
      moment += t * (p + q);  // triangle (o, p, q): centroid (p + q) / 3 relative to o
    }
    mesh.cell_volumes[c] = 0.5 * a2;
    mesh.cell_centres[c] = o + moment * (1.0 / (3.0 * a2));
  }

  mesh.face_centres.resize(static_cast<std::size_t>(n_faces));
  mesh.face_area_vectors.resize(static_cast<std::size_t>(n_faces));
  mesh.face_areas.resize(static_cast<std::size_t>(n_faces));
  mesh.face_owner_distances.resize(static_cast<std::size_t>(n_faces));
  mesh.face_neighbour_distances.resize(static_cast<std::size_t>(n_internal));
  mesh.face_deltas.resize(static_cast<std::size_t>(n_faces));
  mesh.face_weights.resize(static_cast<std::size_t>(n_faces));
  for (int f = 0; f < n_faces; ++f) {
    const auto nodes = mesh.nodes_of_face(f);
    const Vec3& a = x[nodes[0]];
    const Vec3& b = x[nodes[1]];
    const Vec3 d = b - a;
    // The owner walks a -> b counter-clockwise, so its outside is on the right: (dy, -dx).
    const Vec3 s{{d[1], -d[0], 0.0}};
    const Vec3 xf = midpoint(a, b);
    const Vec3& xp = mesh.cell_centres[mesh.owner[f]];
    mesh.face_centres[f] = xf;
    mesh.face_area_vectors[f] = s;
    mesh.face_areas[f] = norm(s);
    mesh.face_owner_distances[f] = norm(xf - xp);
    if (f < n_internal) {
      const Vec3& xn = mesh.cell_centres[mesh.neighbour[f]];
      mesh.face_neighbour_distances[f] = norm(xn - xf);
      mesh.face_deltas[f] = xn - xp;
      // OpenFOAM surfaceInterpolation::makeWeights: distances along the face normal.
      const double own = std::abs(dot(s, xf - xp));
      const double nei = std::abs(dot(s, xn - xf));
      mesh.face_weights[f] = nei / (own + nei);
    } else {
      mesh.face_deltas[f] = xf - xp;
      mesh.face_weights[f] = 1.0;
    }
  }

  mesh.bounds = BoundingBox{x.front(), x.front()};
  for (const Vec3& p : x) {
    for (int k = 0; k < 3; ++k) {
      mesh.bounds.min[k] = std::min(mesh.bounds.min[k], p[k]);
      mesh.bounds.max[k] = std::max(mesh.bounds.max[k], p[k]);
    }
  }
}

Mesh make_rectangle_mesh(int nx, int ny, double width, double height, Vec2 origin) {
  if (nx < 1 || ny < 1 || !(width > 0.0) || !(height > 0.0)) {
    throw InputError(
        fmt::format("make_rectangle_mesh: need nx, ny >= 1 and a positive size "
                    "(got {} x {} cells, {} x {} m)",
                    nx, ny, width, height));
  }
  MeshInput input;
  input.source = fmt::format("rectangle {}x{}", nx, ny);
  auto point = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      input.points.push_back(Vec3{{origin[0] + width * i / nx, origin[1] + height * j / ny, 0.0}});
    }
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      input.add_cell({point(i, j), point(i + 1, j), point(i + 1, j + 1), point(i, j + 1)});
    }
  }
  BoundaryGroup bottom{"bottom", {}}, right{"right", {}}, top{"top", {}}, left{"left", {}};
  for (int i = 0; i < nx; ++i) {
    bottom.edges.push_back({point(i, 0), point(i + 1, 0)});
    top.edges.push_back({point(i + 1, ny), point(i, ny)});
  }
  for (int j = 0; j < ny; ++j) {
    right.edges.push_back({point(nx, j), point(nx, j + 1)});
    left.edges.push_back({point(0, j + 1), point(0, j)});
  }
  input.boundary = {bottom, right, top, left};
  return build_mesh(std::move(input));
}

}  // namespace ember::mesh
