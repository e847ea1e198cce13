// Least-squares cell gradients (Moukalled et al. 2016, Sec. 9.3; Ferziger & Peric Sec. 9.8):
// grad phi_P minimises sum_k w_k (phi_k - phi_P - grad phi_P . d_k)^2 over the neighbours k
// across the faces of P, with w_k = 1 / |d_k|^2. Boundary faces whose value is known (fixed
// value conditions) join as points at the face centre with that value; faces of other
// conditions are left out unless the cell would be left with too few points. Exact for linear
// fields on any mesh. The 3x3 normal matrices are inverted once per mesh and mask, and folded
// with the weights into one vector per cell-face pair, so that a gradient is
// grad phi_P = sum_k c_k (phi_k - phi_P): a gather per cell, run on the OpenMP threads.
#pragma once

#include <span>
#include <vector>

#include "core/vec.hpp"
#include "mesh/mesh.hpp"

namespace ember::cfd {

class LeastSquaresGradient {
 public:
  // use_boundary_face[b] for boundary face n_internal_faces() + b.
  LeastSquaresGradient(const mesh::Mesh& m, std::vector<char> use_boundary_face);
  // phi_boundary: the value on each boundary face (size n_boundary_faces()).
  void compute(std::span<const double> phi, std::span<const double> phi_boundary,
               std::span<Vec3> grad) const;
  [[nodiscard]] std::vector<Vec3> compute(std::span<const double> phi,
                                          std::span<const double> phi_boundary) const;

 private:
  const mesh::Mesh* mesh_;
  std::vector<char> use_;                       // per boundary face, after the rank fix-up
  std::vector<std::array<double, 9>> inverse_;  // per cell, row-major
  // The stencil: for cell c, entries [offsets_[c], offsets_[c + 1]) of `other_` (a cell, or
  // n_cells() + b for boundary face b) and `coefficient_` (inverse x w_k d_k).
  std::vector<int> offsets_, other_;
  std::vector<Vec3> coefficient_;
};

}  // namespace ember::cfd
