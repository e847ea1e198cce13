#include "coupling/cell_locator.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.hpp"

namespace ember::coupling {

CellLocator::CellLocator(const mesh::Mesh& mesh, double grid_size) : mesh_(mesh), h_(grid_size) {
  if (!(grid_size > 0)) throw Error("cell locator: the grid size must be positive");
  edge_offsets_.assign(1, 0);
  for (int c = 0; c < mesh.n_cells(); ++c) {
    for (int f : mesh.faces_of_cell(c)) {
      const auto fi = static_cast<std::size_t>(f);
      const Vec3& s = mesh.face_area_vectors[fi];
      const double length = mesh.face_areas[fi];
      // S points out of the owner: into the owner is -S, into the neighbour +S; the offset from
      // the face's first node, the same for both cells.
      const Vec3& a = mesh.points[static_cast<std::size_t>(mesh.nodes_of_face(f)[0])];
      const double nx = s[0] / length, ny = s[1] / length;
      const double offset = nx * a[0] + ny * a[1];
      const bool owned = mesh.owner[fi] == c;
      const int other = !mesh.is_internal(f) ? -1 : owned ? mesh.neighbour[fi] : mesh.owner[fi];
      edges_.push_back(owned ? Edge{-nx, -ny, -offset, other} : Edge{nx, ny, offset, other});
    }
    edge_offsets_.push_back(static_cast<std::uint32_t>(edges_.size()));
  }
  const auto& b = mesh.bounding_box();
  lo_ = {{b.min[0], b.min[1]}};
  nx_ = std::max(1, static_cast<int>(std::ceil((b.max[0] - b.min[0]) / h_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((b.max[1] - b.min[1]) / h_)));
  const auto ng = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  // Two passes (count, fill) over the cells' bounding boxes.
  std::vector<std::array<int, 4>> range(static_cast<std::size_t>(mesh.n_cells()));
  offsets_.assign(ng + 1, 0);
  for (int c = 0; c < mesh.n_cells(); ++c) {
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (int v : mesh.nodes_of_cell(c)) {
      const Vec3& q = mesh.points[static_cast<std::size_t>(v)];
      x0 = std::min(x0, q[0]);
      x1 = std::max(x1, q[0]);
      y0 = std::min(y0, q[1]);
      y1 = std::max(y1, q[1]);
    }
    auto clamp_x = [&](double x) {
      return std::clamp(static_cast<int>((x - lo_[0]) / h_), 0, nx_ - 1);
    };
    auto clamp_y = [&](double y) {
      return std::clamp(static_cast<int>((y - lo_[1]) / h_), 0, ny_ - 1);
    };
    auto& r = range[static_cast<std::size_t>(c)];
    r = {clamp_x(x0), clamp_x(x1), clamp_y(y0), clamp_y(y1)};
    for (int j = r[2]; j <= r[3]; ++j) {
      for (int i = r[0]; i <= r[1]; ++i) ++offsets_[static_cast<std::size_t>(j) * nx_ + i + 1];
    }
  }
  for (std::size_t g = 0; g < ng; ++g) offsets_[g + 1] += offsets_[g];
  cells_.resize(offsets_[ng]);
  std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (int c = 0; c < mesh.n_cells(); ++c) {
    const auto& r = range[static_cast<std::size_t>(c)];
    for (int j = r[2]; j <= r[3]; ++j) {
      for (int i = r[0]; i <= r[1]; ++i) {
        cells_[fill[static_cast<std::size_t>(j) * nx_ + i]++] = static_cast<std::uint32_t>(c);
      }
    }
  }
}

bool CellLocator::inside(int cell, const Vec2& p) const {
  // Cells are convex: p is inside when it is on the inner side of, or on, every face's line.
  const auto c = static_cast<std::size_t>(cell);
  for (std::uint32_t k = edge_offsets_[c]; k < edge_offsets_[c + 1]; ++k) {
    if (signed_distance(edges_[k], p) < 0) return false;
  }
  return true;
}

bool CellLocator::strictly_inside(int cell, const Vec2& p) const {
  const auto c = static_cast<std::size_t>(cell);
  for (std::uint32_t k = edge_offsets_[c]; k < edge_offsets_[c + 1]; ++k) {
    if (!(signed_distance(edges_[k], p) > 0)) return false;
  }
  return true;
}

int CellLocator::walk(int from, const Vec2& p, int max_steps) const {
  // Each step crosses the face that p is farthest outside of: in a mesh of convex cells the walk
  // heads for p, and a few steps cross the thin cells of a wall layer (0.125 mm against a
  // particle's 0.5 mm radius).
  int cell = from;
  for (int step = 0; step < max_steps; ++step) {
    const auto c = static_cast<std::size_t>(cell);
    Crossing crossing;
    for (std::uint32_t k = edge_offsets_[c]; k < edge_offsets_[c + 1]; ++k) {
      crossing.consider(edges_[k], p, static_cast<int>(k));
    }
    if (crossing.inside()) return cell;  // on the inner side of every face
    if (crossing.across < 0) return -1;  // out through the boundary: the grid decides
    cell = crossing.across;
  }
  return -1;
}

int CellLocator::locate_near(int near, const Vec2& p) const {
  const int cell = walk(near, p);
  return cell >= 0 ? cell : locate(p);
}

CellLocator::NearFaces CellLocator::near_faces(int cell, const Vec2& centre, double reach) const {
  NearFaces near;
  const auto c = static_cast<std::size_t>(cell);
  for (std::uint32_t k = edge_offsets_[c]; k < edge_offsets_[c + 1]; ++k) {
    if (!(signed_distance(edges_[k], centre) < reach)) continue;
    near.add(k);
    if (!near.all_listed()) return near;
  }
  find_beyond(cell, centre, reach, near);
  return near;
}

void CellLocator::find_beyond(int cell, const Vec2& centre, double reach, NearFaces& near) const {
  for (int i = 0; i < near.count; ++i) {
    const int across = edges_[near.edge[static_cast<std::size_t>(i)]].neighbour;
    int& beyond = near.beyond[static_cast<std::size_t>(i)] = across;
    if (across < 0) continue;  // a boundary: the grid decides (locate_near)
    // Out of reach: every face of `across` but the one shared with `cell` (across from it).
    const auto a = static_cast<std::size_t>(across);
    for (std::uint32_t k = edge_offsets_[a]; k < edge_offsets_[a + 1]; ++k) {
      if (edges_[k].neighbour != cell && signed_distance(edges_[k], centre) < reach) {
        beyond = -1;
        break;
      }
    }
  }
}

int CellLocator::locate_near(int cell, const NearFaces& near, const Vec2& p) const {
  if (!near.all_listed()) return locate_near(cell, p);
  // walk()'s first step on the listed faces only, in the same order (the same ties).
  Crossing crossing;
  for (int i = 0; i < near.count; ++i) {
    crossing.consider(edges_[near.edge[static_cast<std::size_t>(i)]], p, i);
  }
  if (crossing.inside()) return cell;
  // The walk's second step would stop in a cell listed as beyond the face crossed.
  const int beyond = near.beyond[static_cast<std::size_t>(crossing.which)];
  if (beyond >= 0) return beyond;
  const int found = crossing.across < 0 ? -1 : walk(crossing.across, p, kMaxWalkSteps - 1);
  return found >= 0 ? found : locate(p);
}

CellLocator::Disk CellLocator::locate_disk(int hint, const Vec2& centre, double reach) const {
  Disk disk;
  if (hint >= 0 && hint < mesh_.n_cells()) {
    // walk(hint, centre), its distances at each cell taken once for the walk's step, the test
    // that the centre is strictly inside (locate_from) and the faces within reach (near_faces).
    int cell = hint;
    for (int step = 0; step < kMaxWalkSteps && cell >= 0; ++step) {
      Crossing crossing;
      bool strictly = true;
      NearFaces& near = disk.near;
      near.count = 0;
      const auto c = static_cast<std::size_t>(cell);
      for (std::uint32_t k = edge_offsets_[c]; k < edge_offsets_[c + 1]; ++k) {
        const double d = signed_distance(edges_[k], centre);
        crossing.consider(d, edges_[k], static_cast<int>(k));
        strictly = strictly && d > 0;
        if (d < reach) near.add(k);
      }
      if (!crossing.inside()) {
        cell = crossing.across;  // -1: out through the boundary, the grid decides
        continue;
      }
      if (!strictly) break;  // on a face: the grid decides between its cells
      disk.cell = cell;
      if (near.all_listed()) find_beyond(cell, centre, reach, near);
      return disk;
    }
  }
  disk.cell = locate(centre);
  disk.near = disk.cell < 0 ? NearFaces{} : near_faces(disk.cell, centre, reach);
  return disk;
}

std::uint64_t CellLocator::beyond_the_face(const Disk& disk, const Vec2& centre, double reach,
                                           std::span<const Vec2> unit) const {
  // locate_near's crossing with one face listed: beyond it when strictly outside its line.
  const Edge& e = edges_[disk.near.edge[0]];
  std::uint64_t beyond = 0;
  for (std::size_t k = 0; k < unit.size(); ++k) {
    const Vec2 p = centre + reach * unit[k];
    beyond |= static_cast<std::uint64_t>(signed_distance(e, p) < 0) << k;
  }
  return beyond;
}

int CellLocator::locate_from(int hint, const Vec2& p) const {
  // A cell that holds p strictly inside is locate()'s answer; p on a face goes to the grid,
  // whose order decides between the two cells.
  if (hint >= 0 && hint < mesh_.n_cells()) {
    const int cell = walk(hint, p);
    if (cell >= 0 && strictly_inside(cell, p)) return cell;
  }
  return locate(p);
}

int CellLocator::locate(const Vec2& p) const {
  const double gx = (p[0] - lo_[0]) / h_;
  const double gy = (p[1] - lo_[1]) / h_;
  if (!(gx >= 0 && gy >= 0 && gx < nx_ + 1e-9 && gy < ny_ + 1e-9)) return -1;
  const int i = std::min(static_cast<int>(gx), nx_ - 1);
  const int j = std::min(static_cast<int>(gy), ny_ - 1);
  const std::size_t g = static_cast<std::size_t>(j) * nx_ + i;
  for (std::uint32_t k = offsets_[g]; k < offsets_[g + 1]; ++k) {
    const int c = static_cast<int>(cells_[k]);
    if (inside(c, p)) return c;
  }
  return -1;
}

double CellLocator::mean_candidates() const {
  return static_cast<double>(cells_.size()) / static_cast<double>(offsets_.size() - 1);
}

}  // namespace ember::coupling
