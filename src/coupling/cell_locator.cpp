#include "coupling/cell_locator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace ember::coupling {

CellLocator::CellLocator(const mesh::Mesh& mesh, double grid_size) : mesh_(mesh), h_(grid_size) {
  if (!(grid_size > 0)) throw Error("cell locator: the grid size must be positive");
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
  // Cells are convex and counter-clockwise (mesh.hpp): p is inside when it is left of, or on,
  // every edge.
  const auto nodes = mesh_.nodes_of_cell(cell);
  const std::size_t n = nodes.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& a = mesh_.points[static_cast<std::size_t>(nodes[k])];
    const Vec3& b = mesh_.points[static_cast<std::size_t>(nodes[(k + 1) % n])];
    const double side = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
    if (side < 0) return false;
  }
  return true;
}

double CellLocator::distance_to_edges(int cell, const Vec2& p) const {
  const auto nodes = mesh_.nodes_of_cell(cell);
  const std::size_t n = nodes.size();
  double nearest = std::numeric_limits<double>::max();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& a = mesh_.points[static_cast<std::size_t>(nodes[k])];
    const Vec3& b = mesh_.points[static_cast<std::size_t>(nodes[(k + 1) % n])];
    const double ex = b[0] - a[0], ey = b[1] - a[1];
    const double side = ex * (p[1] - a[1]) - ey * (p[0] - a[0]);
    nearest = std::min(nearest, side / std::hypot(ex, ey));
  }
  return nearest;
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
