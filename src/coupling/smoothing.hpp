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
// left as it is. The matrix depends on the mesh only, so it is factorised once (sparse LDL^T) and
// each smoothing is two triangular solves; the orthogonal part of the face diffusion only (the
// non-orthogonal correction would make it iterative, and the kernel's exact shape is no target).
//
// Usage: CellSmoothing s(mesh, 0.002); CellSmoothing::Work w; s.smooth(per_volume_field, w);
// The object is not changed by smoothing: threads may smooth at once, each with its own Work.
// Limitations: the kernel is that of one implicit step (sharper peak and longer tails than a
// Gaussian of the same width); walls reflect it (no flux), they do not absorb it.
#pragma once

#include <Eigen/SparseCholesky>
#include <span>
#include <vector>

#include "cfd/linear_system.hpp"
#include "mesh/mesh.hpp"

namespace ember::coupling {

class CellSmoothing {
 public:
  // sigma: the kernel's standard deviation in each direction [m], > 0.
  CellSmoothing(const mesh::Mesh& mesh, double sigma);

  // The vectors of one solve, held by the caller so that several may run at once.
  struct Work {
    cfd::Vector rhs, solution;
  };

  // phi (a density: per unit volume) replaced by its smoothed field, in place.
  void smooth(std::span<double> phi, Work& work) const;
  // Several fields at once, side by side on the threads there are (the same result as one by
  // one); work[k] for fields[k], at least as many as fields.
  void smooth(std::span<const std::span<double>> fields, std::span<Work> work) const;

 private:
  const mesh::Mesh& mesh_;
  Eigen::SimplicialLDLT<cfd::SparseMatrix> factors_;
};

}  // namespace ember::coupling
