#include "mesh/mesh_quality.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ember::mesh {
namespace {

Vec2 xy(const Vec3& v) { return {{v[0], v[1]}}; }

}  // namespace

MeshQuality mesh_quality(const Mesh& m) {
  MeshQuality q;
  const auto nc = static_cast<std::size_t>(m.n_cells());
  q.cell_non_orthogonality.assign(nc, 0.0);
  q.cell_skewness.assign(nc, 0.0);
  q.cell_aspect_ratio.assign(nc, 1.0);
  double sum = 0;
  for (int f = 0; f < m.n_faces(); ++f) {
    const auto fi = static_cast<std::size_t>(f);
    const Vec2 s = xy(m.face_area_vectors[fi]);
    const Vec2 d = xy(m.face_deltas[fi]);  // x_N - x_P, or x_f - x_P on the boundary
    const double cosine = std::clamp(dot(s, d) / (norm(s) * norm(d)), -1.0, 1.0);
    const double angle = std::acos(cosine) * 180.0 / std::numbers::pi;
    const auto owner = static_cast<std::size_t>(m.owner[fi]);
    q.cell_non_orthogonality[owner] = std::max(q.cell_non_orthogonality[owner], angle);
    if (!m.is_internal(f)) continue;
    const auto neighbour = static_cast<std::size_t>(m.neighbour[fi]);
    q.cell_non_orthogonality[neighbour] = std::max(q.cell_non_orthogonality[neighbour], angle);
    sum += angle;
    q.max_non_orthogonality = std::max(q.max_non_orthogonality, angle);
    // Where the line P -> N crosses the face's line: P + t d with (P + t d - x_f) . s = 0.
    const Vec2 p = xy(m.cell_centres[owner]);
    const Vec2 c = xy(m.face_centres[fi]);
    const double t = dot(c - p, s) / dot(d, s);
    const double skew = norm(p + t * d - c) / norm(d);
    q.cell_skewness[owner] = std::max(q.cell_skewness[owner], skew);
    q.cell_skewness[neighbour] = std::max(q.cell_skewness[neighbour], skew);
    q.max_skewness = std::max(q.max_skewness, skew);
  }
  q.mean_non_orthogonality = m.n_internal_faces() > 0 ? sum / m.n_internal_faces() : 0.0;
  for (int c = 0; c < m.n_cells(); ++c) {
    const auto nodes = m.nodes_of_cell(c);
    double lo = INFINITY, hi = 0;
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      const double e = norm(xy(m.points[static_cast<std::size_t>(nodes[(k + 1) % nodes.size()])]) -
                            xy(m.points[static_cast<std::size_t>(nodes[k])]));
      lo = std::min(lo, e);
      hi = std::max(hi, e);
    }
    q.cell_aspect_ratio[static_cast<std::size_t>(c)] = hi / lo;
    q.max_aspect_ratio = std::max(q.max_aspect_ratio, hi / lo);
    (nodes.size() == 3 ? q.triangles : nodes.size() == 4 ? q.quadrilaterals : q.other_cells) += 1;
  }
  return q;
}

}  // namespace ember::mesh
