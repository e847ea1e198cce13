// Diffusion smoothing of cell fields from the particles (Sun & Xiao 2015, "Diffusion-based
// coarse graining in hybrid continuum-discrete solvers", Int. J. Multiphase Flow 72): the solids
// fraction and the particles' reactions on the gas, which the cell shares put in the cells a
// particle overlaps, are spread over a length set by the user instead of by the mesh. Without it
// a cell smaller than a bead cannot hold one, and the void fraction (and every correlation that
// reads it) depends on the cell size; with it, a fine mesh at the tube resolves the gas's thermal
// layer while the solids fraction stays a property of the bed.
//
// One implicit step of the diffusion equation, (V - L^2 lap) phi~ = V phi, with no flux through
// any boundary: the Green's function of (1 - L^2 lap) in the plane has a variance of 2 L^2 in
// each direction, so L = sigma / sqrt(2) for the width sigma given (the standard deviation of the
// kernel along x or y, the "bandwidth" of Sun & Xiao over sqrt 2). The boundary fluxes vanish and
// the face fluxes cancel in pairs, so sum_c V_c phi~_c = sum_c V_c phi_c to round-off: the solids
// volume, the momentum and the heat given to the gas are conserved exactly. A uniform field is
// left as it is. The matrix depends on the mesh only, so it is factorised once (sparse LDL^T,
// cfd/sparse_ldlt.hpp) and each smoothing is two triangular solves; the orthogonal part of the
// face diffusion only (the non-orthogonal correction would make it iterative, and the kernel's
// exact shape is no target). Several fields are solved together, their values side by side in
// each row, so that the factor (larger than a core's cache on the cases' meshes) is read once
// for all of them; the arithmetic is that of Eigen's SimplicialLDLT::solve, field by field, to
// the bit.
//
// Usage: CellSmoothing s(mesh, 0.002); CellSmoothing::Work w; s.smooth(per_volume_field, w);
// The object is not changed by smoothing: threads may smooth at once, each with its own Work.
// Limitations: the kernel is that of one implicit step (sharper peak and longer tails than a
// Gaussian of the same width); walls reflect it (no flux), they do not absorb it.
#pragma once

#include <span>
#include <vector>

#include "cfd/linear_system.hpp"
#include "cfd/sparse_ldlt.hpp"
#include "mesh/mesh.hpp"

namespace ember::coupling {

class CellSmoothing {
 public:
  // sigma: the kernel's standard deviation in each direction [m], > 0.
  CellSmoothing(const mesh::Mesh& mesh, double sigma);

  // The work space of one solve, held by the caller so that several may run at once.
  struct Work {
    std::vector<double> panel;  // the fields' values side by side, in the factor's order
  };

  // phi (a density: per unit volume) replaced by its smoothed field, in place.
  void smooth(std::span<double> phi, Work& work) const;
  // Several fields at once (the same result as one by one), each of the cells' length.
  void smooth(std::span<const std::span<double>> fields, Work& work) const;

 private:
  // Solves L D L^T y = P V phi for `Fields` fields at once (at most SparseLdlt::kMaxFields),
  // P^T y into them.
  template <int Fields>
  void solve(std::span<const std::span<double>> fields, Work& work) const;

  const mesh::Mesh& mesh_;
  cfd::SparseLdlt factors_;  // P A P^T = L D L^T (Eigen's SimplicialLDLT with AMD, to the bit)
};

}  // namespace ember::coupling
