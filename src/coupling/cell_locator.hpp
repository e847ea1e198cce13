// Finding the CFD cell that holds a point without scanning the mesh: the paper's search (Fig. 1).
// A uniform grid of square "DEM cells" covers the mesh; each grid cell lists, once, the CFD cells
// whose bounding boxes overlap it. A query tests only those, with an exact point-in-cell test.
// The test uses each cell's faces as lines n . x = c with n the unit normal into the cell; the two
// cells of a face use the same line with opposite signs, so the cells tile the mesh without gaps
// or overlaps (a point on a face is in both, and locate() takes the one listed first).
#pragma once

#include <array>
#include <cstdint>
#include <span>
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

  // The cell holding p when p is near cell `near` (a point of a particle whose centre is in
  // it): found by walking from `near` across the faces p is outside of, else by locate(p). The
  // same answer as locate() but for points on a face (either of its cells).
  [[nodiscard]] int locate_near(int near, const Vec2& p) const;

  // The faces of a cell whose lines pass within `reach` of a point, in the cell's own order: the
  // only ones a point within `reach` of it can be outside of. None: a circle of radius `reach`
  // about the point lies in the cell. With each, the cell across it when that cell's other
  // faces all lie out of reach (then every point within reach beyond the face is in it), else -1
  // (a boundary face, or a cell the circle reaches past).
  static constexpr int kMaxNearFaces = 8;
  struct NearFaces {
    std::array<std::uint32_t, kMaxNearFaces> edge{};
    std::array<int, kMaxNearFaces> beyond{};
    int count = 0;  // kMaxNearFaces + 1: more than that, none used (locate_near walks on all)
    [[nodiscard]] bool all_listed() const { return count <= kMaxNearFaces; }
    void add(std::uint32_t e) {  // a face within reach, in the cell's order
      if (count < kMaxNearFaces) {
        edge[static_cast<std::size_t>(count++)] = e;
      } else {
        count = kMaxNearFaces + 1;  // too many to list
      }
    }
  };
  [[nodiscard]] NearFaces near_faces(int cell, const Vec2& centre, double reach) const;
  // locate_near(cell, p) for a point p within `reach` of `centre`, with near = near_faces(cell,
  // centre, reach): the walk's first step looks only at those faces (p is inside the others,
  // by the gap of at least reach - |p - centre|), and its second, in a cell listed as beyond
  // the face it crossed, would find p inside by the same gap (and inside the face crossed, whose
  // line it shares with the opposite sign), so the answer is locate_near()'s.
  [[nodiscard]] int locate_near(int cell, const NearFaces& near, const Vec2& p) const;

  // A particle's cell and the faces of it within its radius: locate_from(hint, centre) and then
  // near_faces(cell, centre, reach), the same answers, with the cell's distances from the
  // centre taken once for both (the test that the centre is strictly inside, and the list).
  // cell -1: the centre is outside the mesh (no faces listed).
  struct Disk {
    int cell = -1;
    NearFaces near;
  };
  [[nodiscard]] Disk locate_disk(int hint, const Vec2& centre, double reach) const;
  // For a disk with one face listed and its cell beyond (disk.near.count == 1 and
  // disk.near.beyond[0] >= 0): bit k set when the point centre + reach * unit[k] (|unit[k]| < 1,
  // at most 64 points) lies beyond that face, in near.beyond[0], clear when it lies in
  // disk.cell; locate_near's cells, found without a call per point.
  [[nodiscard]] std::uint64_t beyond_the_face(const Disk& disk, const Vec2& centre, double reach,
                                              std::span<const Vec2> unit) const;

  // locate(p), looked for first by walking from cell `hint` (a particle's cell of the last gas
  // step: it moves less than a cell or two in one). A cell that holds p strictly inside is the only
  // one that holds it, so the answer is always locate()'s; only a miss, or a point on a face,
  // goes to the grid. A hint of -1 (none) goes to the grid at once.
  [[nodiscard]] int locate_from(int hint, const Vec2& p) const;

  // Whether cell `cell` holds p (the exact test of locate()).
  [[nodiscard]] bool contains(int cell, const Vec2& p) const { return inside(cell, p); }

  // Average number of CFD cells listed per grid cell (a measure of the search cost).
  [[nodiscard]] double mean_candidates() const;

 private:
  [[nodiscard]] bool inside(int cell, const Vec2& p) const;
  // The cell reached from `from` by stepping across the face p is farthest outside of, until p
  // is on the inner side of every face; -1 when the walk leaves the mesh or takes too long.
  [[nodiscard]] int walk(int from, const Vec2& p, int max_steps = kMaxWalkSteps) const;
  // Capped, since a walk on a mesh of convex cells can circle.
  static constexpr int kMaxWalkSteps = 16;
  [[nodiscard]] bool strictly_inside(int cell, const Vec2& p) const;
  // Fills near.beyond for the faces listed (all of them listed).
  void find_beyond(int cell, const Vec2& centre, double reach, NearFaces& near) const;

  // A face of a cell as the line n . x = offset, n the unit normal into the cell, and the cell
  // on its other side (-1 on the boundary).
  struct Edge {
    double nx, ny, offset;
    int neighbour;
  };
  [[nodiscard]] static double signed_distance(const Edge& e, const Vec2& p) {
    return e.nx * p[0] + e.ny * p[1] - e.offset;
  }
  // One step of a walk: of the faces considered in turn, the one p is farthest outside of (the
  // first of equals), the cell across it, and the caller's number for it. Shared by both walks,
  // whose answers must agree.
  struct Crossing {
    double farthest = 0;
    int across = -1;
    int which = -1;
    void consider(const Edge& e, const Vec2& p, int number) {
      consider(signed_distance(e, p), e, number);
    }
    void consider(double d, const Edge& e, int number) {  // d: e's signed distance of p
      if (d < farthest) {
        farthest = d;
        across = e.neighbour;
        which = number;
      }
    }
    [[nodiscard]] bool inside() const { return farthest == 0; }
  };

  const mesh::Mesh& mesh_;
  std::vector<Edge> edges_;  // the faces of cell c: edge_offsets_[c], [c + 1]
  std::vector<std::uint32_t> edge_offsets_;
  Vec2 lo_{};
  double h_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> offsets_, cells_;  // CSR: grid cell -> CFD cells
};

}  // namespace ember::coupling
