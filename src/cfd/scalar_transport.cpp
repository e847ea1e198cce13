#include "cfd/scalar_transport.hpp"

#include <fmt/format.h>

#include <limits>

#include "cfd/discretisation.hpp"
#include "cfd/turbulence.hpp"
#include "core/error.hpp"

namespace ember::cfd {

template <class Spec>
std::vector<const Spec*> specs_by_patch(const mesh::Mesh& m, const std::vector<Spec>& specs) {
  std::vector<const Spec*> by_patch(m.patches.size(), nullptr);
  for (const Spec& s : specs) {
    const int p = m.find_patch(s.patch);
    if (p < 0) {
      throw InputError(fmt::format("cfd: boundary condition for unknown patch '{}'; patches: {}",
                                   s.patch, fmt::join(m.patch_names(), ", ")));
    }
    if (by_patch[p]) throw InputError("cfd: two boundary conditions for patch '" + s.patch + "'");
    by_patch[p] = &s;
  }
  for (std::size_t p = 0; p < by_patch.size(); ++p) {
    if (!by_patch[p]) {
      throw InputError("cfd: no boundary condition for patch '" + m.patches[p].name + "'");
    }
  }
  return by_patch;
}

template std::vector<const ScalarBoundarySpec*> specs_by_patch(
    const mesh::Mesh&, const std::vector<ScalarBoundarySpec>&);
template std::vector<const FlowBoundarySpec*> specs_by_patch(const mesh::Mesh&,
                                                             const std::vector<FlowBoundarySpec>&);
template std::vector<const TurbulenceBoundarySpec*> specs_by_patch(
    const mesh::Mesh&, const std::vector<TurbulenceBoundarySpec>&);

ScalarTransport::ScalarTransport(const mesh::Mesh& m,
                                 const std::vector<ScalarBoundarySpec>& boundaries,
                                 ScalarTransportSettings settings)
    : mesh_(&m),
      settings_(std::move(settings)),
      scheme_(make_convection_scheme(settings_.convection)),
      solver_(make_linear_solver(settings_.solver)),
      pattern_(m),
      matrix_(pattern_.make_matrix()),
      system_(m),
      bc_(m),
      phi_(m.n_cells(), 0.0),
      phi_old_(m.n_cells(), 0.0),
      grad_(m.n_cells()) {
  std::vector<char> use(m.n_boundary_faces(), 0);
  for (const ScalarBoundarySpec* s : specs_by_patch(m, boundaries)) {
    boundaries_.push_back(make_scalar_boundary(*s));
    const mesh::Patch& patch = m.patch(s->patch);
    for (int f = patch.start; f < patch.end(); ++f) {
      use[f - m.n_internal_faces()] = boundaries_.back()->fixes_value() ? 1 : 0;
    }
  }
  gradient_op_ = std::make_unique<LeastSquaresGradient>(m, std::move(use));
  update_boundary();
}

void ScalarTransport::update_boundary() {
  for (std::size_t p = 0; p < boundaries_.size(); ++p) {
    boundaries_[p]->coefficients(*mesh_, mesh_->patches[p], phi_, bc_);
  }
  gradient_op_->compute(phi_, bc_.face_values(*mesh_, phi_), grad_);
  phi_at_update_ = phi_;
}

std::vector<double> ScalarTransport::boundary_values() const {
  return bc_.face_values(*mesh_, phi_);
}

std::vector<double> ScalarTransport::boundary_diffusive_flux(std::span<const double> gamma) const {
  std::vector<double> flux(static_cast<std::size_t>(mesh_->n_boundary_faces()));
  cfd::boundary_diffusive_flux(*mesh_, gamma, bc_, phi_, grad_, flux);
  return flux;
}

double ScalarTransport::iterate(const ScalarEquationTerms& t) {
  const mesh::Mesh& m = *mesh_;
  // The boundary values and gradient are those of the end of the last pass unless phi changed
  // since (the caller bounded it, or set a new field): then they are made again.
  if (phi_ != phi_at_update_) update_boundary();
  system_.clear();
  if (!t.diffusivity.empty()) add_diffusion(m, t.diffusivity, bc_, grad_, system_);
  if (!t.mass_flux.empty()) add_convection(m, t.mass_flux, bc_, *scheme_, phi_, grad_, system_);
  if (t.time_step > 0.0) {
    add_euler_ddt(m, t.rho_alpha, t.rho_alpha_old, phi_old_, t.time_step, system_);
  }
  add_source(m, t.source_explicit, t.source_implicit, system_);
  relax(settings_.relaxation, phi_, system_);
  const double residual =
      t.residual ? system_.normalised_residual(m, phi_) : std::numeric_limits<double>::quiet_NaN();
  pattern_.fill(system_, matrix_);
  x_ = Eigen::Map<const Vector>(phi_.data(), m.n_cells());
  b_ = Eigen::Map<const Vector>(system_.source.data(), m.n_cells());
  solver_->solve(matrix_, b_, x_, settings_.name);
  Eigen::Map<Vector>(phi_.data(), m.n_cells()) = x_;
  if (settings_.report_final_residual) final_residual_ = system_.normalised_residual(m, phi_);
  update_boundary();
  return residual;
}

int ScalarTransport::solve_steady(const ScalarEquationTerms& terms, double tolerance,
                                  int max_iterations) {
  double residual = 0.0;
  for (int i = 0; i < max_iterations; ++i) {
    residual = iterate(terms);
    if (residual < tolerance) return i + 1;
  }
  throw RunError(
      fmt::format("cfd: scalar transport not converged after {} iterations "
                  "(residual {:.3e}, tolerance {:.1e})",
                  max_iterations, residual, tolerance));
}

void ScalarTransport::advance(const ScalarEquationTerms& terms, int outer) {
  phi_old_ = phi_;
  for (int i = 0; i < outer; ++i) iterate(terms);
}

}  // namespace ember::cfd
