// Finding the CFD cell that holds a point without scanning the mesh: the paper's search (Fig. 1).
// A uniform grid of square "DEM cells" covers the mesh; each grid cell lists, once, the CFD cells
// whose bounding boxes overlap it. A query tests only those, with an exact point-in-cell test.
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec.hpp"
#include "mesh/mesh.hpp"

namespace ember::coupling {

class CellLocator {
 public:
  // grid_size: edge of the grid cells [m]; the DEM cell size is the natural choice.
  CellLocator(const mesh::Mesh& mesh, double grid_size);

  // The CFD cell holding p, or -1 outside the mesh. A point on a face shared by two cells goes
  // to the one listed first (deterministic).
  [[nodiscard]] int locate(const Vec2& p) const;

  // Whether cell `cell` holds p (the exact test of locate()).
  [[nodiscard]] bool contains(int cell, const Vec2& p) const { return inside(cell, p); }
  // The distance from p to the nearest edge line of convex cell `cell`: positive inside, so a
  // circle of radius r about p lies in the cell when it is at least r.
  [[nodiscard]] double distance_to_edges(int cell, const Vec2& p) const;

  // Average number of CFD cells listed per grid cell (a measure of the search cost).
  [[nodiscard]] double mean_candidates() const;

 private:
  [[nodiscard]] bool inside(int cell, const Vec2& p) const;

  const mesh::Mesh& mesh_;
  Vec2 lo_{};
  double h_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> offsets_, cells_;  // CSR: grid cell -> CFD cells
};

}  // namespace ember::coupling
