#include "cfd/energy.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace ember::cfd {
namespace {

std::vector<ScalarBoundarySpec> temperature_specs(const std::vector<ThermalBoundarySpec>& specs) {
  std::vector<ScalarBoundarySpec> out;
  for (const ThermalBoundarySpec& s : specs) {
    if (s.type == "fixed_temperature" || s.type == "inlet") {
      out.push_back({s.patch, "fixed_value", s.temperature, nullptr});
    } else if (s.type == "adiabatic" || s.type == "outlet") {
      out.push_back({s.patch, "zero_gradient", 0.0, nullptr});
    } else {
      throw InputError(
          fmt::format("cfd: unknown thermal boundary '{}' on patch '{}'; valid: fixed_temperature, "
                      "adiabatic, inlet, outlet",
                      s.type, s.patch));
    }
  }
  return out;
}

}  // namespace

EnergySolver::EnergySolver(const mesh::Mesh& m, FluidProperties fluid, ThermalProperties thermal,
                           const std::vector<ThermalBoundarySpec>& boundaries,
                           ScalarTransportSettings settings)
    : mesh_(&m),
      fluid_(fluid),
      thermal_(thermal),
      t_(m, temperature_specs(boundaries), std::move(settings)),
      q_(m.n_cells(), 0.0),
      gamma_(m.n_faces(), 0.0) {
  if (thermal_.specific_heat <= 0.0 || thermal_.conductivity < 0.0 ||
      thermal_.prandtl_turbulent <= 0.0) {
    throw InputError("cfd: specific heat and Pr_t must be positive, conductivity not negative");
  }
}

void EnergySolver::take_diffusivity(const FlowSolver& flow, const TurbulenceModel* turbulence) {
  const mesh::Mesh& m = *mesh_;
  const double cp = thermal_.specific_heat;
  FaceScalarField& alpha_f = work_.alpha_f;
  FaceScalarField& mu_t_f = work_.mu_t_f;
  alpha_f.resize(static_cast<std::size_t>(m.n_faces()));
  interpolate(m, flow.void_fraction(), alpha_f);
  // k_eff / c_f = k_f / c_f + mu_t / Pr_t on the faces; the wall function replaces the wall
  // faces' value (without alpha), then alpha multiplies all.
  mu_t_f.assign(static_cast<std::size_t>(m.n_faces()), 0.0);
  if (turbulence) interpolate(m, turbulence->turbulent_viscosity(), mu_t_f);
  parallel_for(m.n_faces(), [&](int f) {
    gamma_[f] = thermal_.conductivity / cp + mu_t_f[f] / thermal_.prandtl_turbulent;
  });
  if (turbulence) {
    const double prandtl = fluid_.viscosity * cp / thermal_.conductivity;
    turbulence->thermal_wall_diffusivity(prandtl, thermal_.prandtl_turbulent, gamma_);
  }
  parallel_for(m.n_faces(), [&](int f) { gamma_[f] *= alpha_f[f]; });
}

double EnergySolver::transport(const FlowSolver& flow, double time_step) {
  const int nc = mesh_->n_cells();
  const double cp = thermal_.specific_heat;
  const CellScalarField& alpha = flow.void_fraction();
  CellScalarField& source = work_.source;
  CellScalarField& rho_alpha = work_.rho_alpha;
  CellScalarField& rho_alpha_old = work_.rho_alpha_old;
  for (CellScalarField* c : {&source, &rho_alpha, &rho_alpha_old}) {
    c->resize(static_cast<std::size_t>(nc));
  }
  parallel_for(nc, [&](int c) {
    source[c] = q_[c] / cp;
    rho_alpha[c] = fluid_.density * alpha[c];
    rho_alpha_old[c] = fluid_.density * flow.void_fraction_old()[c];
  });
  ScalarEquationTerms terms;
  terms.mass_flux = flow.mass_flux();
  terms.diffusivity = gamma_;
  terms.source_explicit = source;
  terms.rho_alpha = rho_alpha;
  terms.rho_alpha_old = rho_alpha_old;
  terms.time_step = time_step;
  terms.residual = time_step == 0.0;
  return t_.iterate(terms);
}

double EnergySolver::iterate(const FlowSolver& flow, const TurbulenceModel* turbulence,
                             double time_step) {
  take_diffusivity(flow, turbulence);
  return transport(flow, time_step);
}

int EnergySolver::solve_steady(const FlowSolver& flow, const TurbulenceModel* turbulence,
                               double tolerance, int max_iterations) {
  double residual = 0.0;
  for (int i = 0; i < max_iterations; ++i) {
    residual = iterate(flow, turbulence);
    if (residual < tolerance) return i + 1;
  }
  throw RunError(
      fmt::format("cfd: energy equation not converged after {} iterations (residual "
                  "{:.3e}, tolerance {:.1e})",
                  max_iterations, residual, tolerance));
}

std::vector<double> EnergySolver::wall_heat_flux() const {
  std::vector<double> q = t_.boundary_diffusive_flux(gamma_);
  for (double& v : q) v *= thermal_.specific_heat;
  return q;
}

}  // namespace ember::cfd
