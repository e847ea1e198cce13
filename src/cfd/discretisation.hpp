// Finite-volume terms on the face-addressed mesh, each adding to a LinearSystem for one scalar
// (or one velocity component). Sign convention: the system is the cell balance
//   sum_f (F_f phi_f - Gamma_f S_f . grad phi_f) + transient = sources,
// with F_f the mass flux out of the owner. Moukalled et al. (2016) Chs. 8, 11, 13.
#pragma once

#include <span>

#include "cfd/boundary_condition.hpp"
#include "cfd/convection_scheme.hpp"
#include "cfd/linear_system.hpp"
#include "mesh/mesh.hpp"

namespace ember::cfd {

// -div(Gamma grad phi). Internal faces: the over-relaxed decomposition S = Delta + k with
// Delta = d |S|^2 / (d . S) (Jasak 1996, Sec. 3.3.1.3; Moukalled Eq. 8.78): the Delta part is
// implicit, D_f = Gamma_f |S|^2 / (d . S), the k part explicit from the interpolated cell
// gradients (pass an empty `grad` to leave the correction out). Boundary faces from the
// condition's normal-gradient coefficients. `gamma` per face.
void add_diffusion(const mesh::Mesh& m, std::span<const double> gamma,
                   const BoundaryCoefficients& bc, std::span<const Vec3> grad, LinearSystem& sys);

// The diffusive flux Gamma_f S_f . grad phi_f out of each face's owner that add_diffusion
// discretises (same decomposition, same gradients): the pressure equation builds the mass flux
// from it so that continuity holds to the linear solver's tolerance.
void diffusive_flux(const mesh::Mesh& m, std::span<const double> gamma,
                    const BoundaryCoefficients& bc, std::span<const double> phi,
                    std::span<const Vec3> grad, std::span<double> flux);
// The same on the boundary faces alone: flux[f - n_internal_faces()] (a wall's heat flux each
// gas step without the internal faces' work).
void boundary_diffusive_flux(const mesh::Mesh& m, std::span<const double> gamma,
                             const BoundaryCoefficients& bc, std::span<const double> phi,
                             std::span<const Vec3> grad, std::span<double> flux);

// div(F phi): implicit upwind plus the scheme's deferred correction from the current phi and
// its gradient (Ferziger & Peric Eq. 5.62). Boundary faces take phi_b from the condition.
void add_convection(const mesh::Mesh& m, std::span<const double> mass_flux,
                    const BoundaryCoefficients& bc, const ConvectionScheme& scheme,
                    std::span<const double> phi, std::span<const Vec3> grad, LinearSystem& sys);

// Several fields whose terms share one matrix (the velocity components: convected by one mass
// flux, diffused with one Gamma), each with its own values, gradient, boundary condition and
// system. The calls below with a span of them loop over the faces once: the internal faces'
// coefficients are the same for all, so each system gets the matrix and the source that the
// one-field call would give it, bit for bit (the one-field calls are these with one field).
struct FieldTerm {
  std::span<const double> phi;  // the field (convection's deferred correction)
  std::span<const Vec3> grad;   // its gradient (empty: no correction where that is allowed)
  const BoundaryCoefficients* bc = nullptr;
  LinearSystem* sys = nullptr;
};
inline constexpr int kMaxFieldsPerTerm = 3;  // a velocity's components

void add_diffusion(const mesh::Mesh& m, std::span<const double> gamma,
                   std::span<const FieldTerm> fields);
void add_convection(const mesh::Mesh& m, std::span<const double> mass_flux,
                    const ConvectionScheme& scheme, std::span<const FieldTerm> fields);

// Implicit Euler, d(rho_alpha phi)/dt ~ (rho_alpha phi - rho_alpha_old phi_old) / dt per unit
// volume (the paper's time scheme).
void add_euler_ddt(const mesh::Mesh& m, std::span<const double> rho_alpha,
                   std::span<const double> rho_alpha_old, std::span<const double> phi_old,
                   double dt, LinearSystem& sys);

// Per-volume source S = S_explicit - S_implicit phi (S_implicit >= 0 keeps the diagonal
// dominant, Patankar Sec. 7.2): source += V S_explicit, diag += V S_implicit.
void add_source(const mesh::Mesh& m, std::span<const double> explicit_part,
                std::span<const double> implicit_coefficient, LinearSystem& sys);

// Implicit under-relaxation (Patankar Eq. 6.1): a_P -> a_P / lambda, b += (1 - lambda) / lambda
// a_P phi_previous; at convergence the equation is unchanged.
void relax(double lambda, std::span<const double> phi_previous, LinearSystem& sys);

}  // namespace ember::cfd
