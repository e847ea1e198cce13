#include "cfd/simplec.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>

#include "cfd/discretisation.hpp"
#include "cfd/face_gather.hpp"
#include "cfd/scalar_transport.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/same_bits.hpp"

namespace ember::cfd {
namespace {

[[gnu::always_inline]] inline Vec3 interpolate_vector(const mesh::Mesh& m, std::span<const Vec3> v,
                                                      int f) {
  const double w = m.face_weights[f];
  return v[m.owner[f]] * w + v[m.neighbour[f]] * (1.0 - w);
}

// Face value of a vector field v with the skewness correction taken from the gradient `grad` (of
// v or of the smooth part of v): linear interpolation gives the
// value where the line P-N meets the face, x_f' = w x_P + (1 - w) x_N, not at the face centre;
// on skewed triangles that is a first-order error in the face flux, which the pressure equation
// turns into first-order velocity errors. The correction (grad v)_f . (x_f - x_f') with the
// interpolated gradient makes it exact for linear fields (Moukalled et al. Sec. 9.5; Ferziger &
// Peric Sec. 9.7).
[[gnu::always_inline]] inline Vec3 interpolate_corrected(const mesh::Mesh& m,
                                                         std::span<const Vec3> v,
                                                         const std::array<CellVectorField, 3>& grad,
                                                         int dim, int f) {
  const int p = m.owner[f];
  const int n = m.neighbour[f];
  const double w = m.face_weights[f];
  const Vec3 offset = m.face_centres[f] - (m.cell_centres[p] * w + m.cell_centres[n] * (1.0 - w));
  Vec3 value = v[p] * w + v[n] * (1.0 - w);
  for (int k = 0; k < dim; ++k) {
    value[k] += dot(grad[k][p] * w + grad[k][n] * (1.0 - w), offset);
  }
  return value;
}

// out = component k of v (fields.hpp's component) into an existing array.
void component_into(std::span<const Vec3> v, int k, std::span<double> out) {
  const auto n = static_cast<std::ptrdiff_t>(v.size());
  parallel_for(n, [&](std::ptrdiff_t i) { out[i] = v[i][k]; });
}

}  // namespace

FlowSolver::FlowSolver(const mesh::Mesh& m, FluidProperties fluid,
                       const std::vector<FlowBoundarySpec>& boundaries, FlowSettings settings)
    : mesh_(&m),
      fluid_(fluid),
      settings_(std::move(settings)),
      scheme_(make_convection_scheme(settings_.convection)),
      pressure_solver_(make_linear_solver(settings_.pressure_solver)),
      pattern_(m),
      matrix_(pattern_.make_matrix()),
      velocity_bc_{BoundaryCoefficients(m), BoundaryCoefficients(m), BoundaryCoefficients(m)},
      pressure_bc_(m),
      u_(m.n_cells()),
      u_old_(m.n_cells()),
      p_(m.n_cells(), 0.0),
      alpha_(m.n_cells(), 1.0),
      alpha_old_(m.n_cells(), 1.0),
      alpha_last_step_(m.n_cells(), 1.0),
      source_explicit_(m.n_cells()),
      source_implicit_(m.n_cells(), 0.0),
      flux_(m.n_faces(), 0.0),
      flux_old_(m.n_faces(), 0.0),
      mu_eff_(m.n_faces(), fluid.viscosity) {
  if (fluid_.density <= 0.0 || fluid_.viscosity < 0.0) {
    throw InputError("cfd: density must be positive and viscosity not negative");
  }
  if (settings_.velocity_relaxation <= 0.0 || settings_.velocity_relaxation > 1.0 ||
      settings_.pressure_relaxation <= 0.0 || settings_.pressure_relaxation > 1.0) {
    throw InputError("cfd: relaxation factors must lie in (0, 1]");
  }
  const int ni = m.n_internal_faces();
  std::vector<char> use_u(m.n_boundary_faces(), 0), use_p(m.n_boundary_faces(), 0);
  for (const FlowBoundarySpec* s : specs_by_patch(m, boundaries)) {
    boundaries_.push_back(make_flow_boundary(*s));
    const auto& bc = *boundaries_.back();
    pressure_fixed_somewhere_ = pressure_fixed_somewhere_ || bc.fixes_pressure();
    const mesh::Patch& patch = m.patch(s->patch);
    for (int f = patch.start; f < patch.end(); ++f) {
      use_u[f - ni] = bc.fixes_velocity() ? 1 : 0;
      use_p[f - ni] = bc.fixes_pressure() ? 1 : 0;
    }
  }
  velocity_gradient_ = std::make_unique<LeastSquaresGradient>(m, std::move(use_u));
  pressure_gradient_ = std::make_unique<LeastSquaresGradient>(m, std::move(use_p));
  pressure_boundary();
  work_.resize(m);
  for (MomentumComponent& part : momentum_) {
    part.system = LinearSystem(m);
    part.matrix = pattern_.make_matrix();
    part.solver = make_linear_solver(settings_.momentum_solver);
    for (CellScalarField* c : {&part.off, &part.s_k, &part.u_old_k}) c->resize(m.n_cells());
    part.face_term.resize(m.n_faces());
  }
  balance_.resize(m.n_cells());
}

void FlowSolver::Workspace::resize(const mesh::Mesh& m) {
  const auto nc = static_cast<std::size_t>(m.n_cells());
  const auto nf = static_cast<std::size_t>(m.n_faces());
  for (FaceScalarField* f :
       {&alpha_f, &alpha_old_f, &gamma, &gamma_p, &phi_hbya, &pressure_flux, &flux_prev}) {
    f->resize(nf);
  }
  for (CellScalarField* c :
       {&rho_alpha, &rho_alpha_old, &a, &sum_off, &r_au, &r_atu, &ddt_coefficient, &divergence}) {
    c->resize(nc);
  }
  for (int k = 0; k < 3; ++k) {
    uk[k].resize(nc);
    diag[k].resize(nc);
    h[k].resize(nc);
    grad_u[k].resize(nc);
  }
  for (CellVectorField* v : {&grad_p_old, &grad_p, &grad_p_new, &hbya}) v->resize(nc);
  system = LinearSystem(m);
}

void FlowSolver::velocity_boundary(int k) {
  for (std::size_t p = 0; p < boundaries_.size(); ++p) {
    boundaries_[p]->velocity_coefficients(*mesh_, mesh_->patches[p], u_, k, velocity_bc_[k]);
  }
}

void FlowSolver::pressure_boundary() {
  const mesh::Mesh& m = *mesh_;
  for (std::size_t p = 0; p < boundaries_.size(); ++p) {
    const mesh::Patch& patch = m.patches[p];
    for (int f = patch.start; f < patch.end(); ++f) {
      const int b = f - m.n_internal_faces();
      if (boundaries_[p]->fixes_pressure()) {
        pressure_bc_.set_fixed_value(b, boundary_delta(m, f), boundaries_[p]->pressure());
      } else {
        pressure_bc_.set_fixed_gradient(b, boundary_delta(m, f), 0.0);
      }
    }
  }
}

std::vector<double> FlowSolver::boundary_pressure() const {
  return pressure_bc_.face_values(*mesh_, p_);
}

Vec3 FlowSolver::boundary_velocity(int face) const {
  const int b = face - mesh_->n_internal_faces();
  const Vec3& up = u_[mesh_->owner[face]];
  Vec3 ub{};
  for (int k = 0; k < mesh_->dimension; ++k) {
    ub[k] = velocity_bc_[k].value_internal[b] * up[k] + velocity_bc_[k].value_boundary[b];
  }
  return ub;
}

std::array<CellVectorField, 3> FlowSolver::velocity_gradient() {
  std::array<CellVectorField, 3> grad;
  velocity_gradient(grad);
  return grad;
}

void FlowSolver::velocity_gradient(std::array<CellVectorField, 3>& grad) {
  const auto nc = static_cast<std::size_t>(mesh_->n_cells());
  velocity_component_.resize(nc);
  for (int k = 0; k < mesh_->dimension; ++k) {
    velocity_boundary(k);
    component_into(u_, k, velocity_component_);
    grad[k].resize(nc);
    velocity_gradient_->compute(velocity_component_,
                                velocity_bc_[k].face_values(*mesh_, velocity_component_), grad[k]);
  }
  for (int k = mesh_->dimension; k < 3; ++k) grad[k].assign(nc, Vec3{});
}

void FlowSolver::initialise_flux() {
  const mesh::Mesh& m = *mesh_;
  for (int k = 0; k < m.dimension; ++k) velocity_boundary(k);
  const FaceScalarField alpha_f = interpolate(m, alpha_);
  for (int f = 0; f < m.n_internal_faces(); ++f) {
    flux_[f] =
        fluid_.density * alpha_f[f] * dot(interpolate_vector(m, u_, f), m.face_area_vectors[f]);
  }
  for (int f = m.n_internal_faces(); f < m.n_faces(); ++f) {
    // A given velocity is superficial: the gas comes in from outside the bed (alpha = 1).
    const double a = boundaries_[m.patch_of_face(f)]->fixes_pressure() ? alpha_f[f] : 1.0;
    flux_[f] = fluid_.density * a * dot(boundary_velocity(f), m.face_area_vectors[f]);
  }
  flux_old_ = flux_;
  alpha_old_ = alpha_;
  alpha_last_step_ = alpha_;
}

void FlowSolver::assemble_momentum() {
  const mesh::Mesh& m = *mesh_;
  const int nc = m.n_cells();
  const int ni = m.n_internal_faces();
  const int nf = m.n_faces();
  const int dim = m.dimension;
  Workspace& work = work_;
  const FaceScalarField& gamma = work.gamma;
  const std::array<CellVectorField, 3>& grad_u = work.grad_u;
  // The components' convection and diffusion in one pass over the faces: one mass flux, one
  // mu_eff, so one matrix; each component its own deferred corrections and boundary values.
  std::array<FieldTerm, 3> fields;
  for (int k = 0; k < dim; ++k) {
    momentum_[k].system.clear();
    fields[k] = {work.uk[k], grad_u[k], &velocity_bc_[k], &momentum_[k].system};
  }
  const std::span<const FieldTerm> components(fields.data(), static_cast<std::size_t>(dim));
  add_convection(m, flux_, *scheme_, components);
  add_diffusion(m, gamma, components);
  for (int k = 0; k < dim; ++k) {
    MomentumComponent& part = momentum_[k];
    if (time_step_ > 0.0) {
      component_into(u_old_, k, part.u_old_k);
      add_euler_ddt(m, work.rho_alpha, work.rho_alpha_old, part.u_old_k, time_step_, part.system);
    }
    component_into(source_explicit_, k, part.s_k);
    add_source(m, part.s_k, source_implicit_, part.system);
  }
  // div(alpha mu (grad u)^T), explicit: sum_f gamma_f (grad u)^T_f . S_f, component k is
  // sum_j (d u_j / d x_k)_f S_j; the face gradients once for all k.
  parallel_for(nf, [&](int f) {
    const Vec3& s = m.face_area_vectors[f];
    std::array<Vec3, 3> g;
    for (int j = 0; j < dim; ++j) {
      g[j] = f < ni ? grad_u[j][m.owner[f]] * m.face_weights[f] +
                          grad_u[j][m.neighbour[f]] * (1.0 - m.face_weights[f])
                    : grad_u[j][m.owner[f]];
    }
    for (int k = 0; k < dim; ++k) {
      double t = 0.0;
      for (int j = 0; j < dim; ++j) t += g[j][k] * s[j];
      momentum_[k].face_term[f] = t * gamma[f];
    }
  });
  for (int k = 0; k < dim; ++k) {
    MomentumComponent& part = momentum_[k];
    LinearSystem& system = part.system;
    const CellScalarField& u = work.uk[k];
    detail::gather_antisymmetric(m, part.face_term, system.source);
    relax(settings_.velocity_relaxation, u, system);
    work.diag[k] = system.diag;
    work.h[k] = system.source;  // without the pressure gradient
    parallel_for(nc, [&](int c) { system.source[c] -= m.cell_volumes[c] * work.grad_p_old[c][k]; });
    part.residual = system.normalised_residual(m, u);
    part.matrix_of_first = k > 0 && same_bits(system.diag, momentum_[0].system.diag);
    if (!part.matrix_of_first) pattern_.fill(system, part.matrix);
  }
}

void FlowSolver::solve_momentum(int k, MomentumComponent& part) {
  const mesh::Mesh& m = *mesh_;
  const int nc = m.n_cells();
  CellScalarField& u = work_.uk[k];
  LinearSystem& system = part.system;
  part.x = Eigen::Map<const Vector>(u.data(), nc);
  part.b = Eigen::Map<const Vector>(system.source.data(), nc);
  MomentumComponent& first = momentum_[0];
  part.iterations = (part.matrix_of_first
                         ? first.solver->solve_same_matrix(first.matrix, part.b, part.x, "momentum")
                         : part.solver->solve(part.matrix, part.b, part.x, "momentum"))
                        .iterations;
  Eigen::Map<Vector>(u.data(), nc) = part.x;
  part.final_residual = settings_.report_final_residuals ? system.normalised_residual(m, u) : 0.0;
  // H(u*) = b - sum_N a_N u*_N.
  system.multiply_off_diagonal(m, u, part.off);
  std::vector<double>& h = work_.h[k];
  parallel_for(nc, [&](int c) { h[c] -= part.off[c]; });
}

void FlowSolver::flux_of_hbya(bool transient, double time_step) {
  const mesh::Mesh& m = *mesh_;
  const int nc = m.n_cells();
  const int ni = m.n_internal_faces();
  const int dim = m.dimension;
  const double rho = fluid_.density;
  const double lambda = settings_.velocity_relaxation;
  Workspace& work = work_;
  const std::vector<double>& a = work.a;
  const std::vector<double>& r_au = work.r_au;
  const std::vector<double>& r_atu = work.r_atu;
  const FaceScalarField& alpha_f = work.alpha_f;
  const FaceScalarField& alpha_old_f = work.alpha_old_f;
  const std::array<CellVectorField, 3>& grad_u = work.grad_u;
  const CellVectorField& u_prev = work.u_prev;
  const FaceScalarField& flux_prev = work.flux_prev;
  CellVectorField& hbya = work.hbya;
  parallel_for(nc, [&](int c) {
    for (int k = 0; k < dim; ++k) {
      hbya[c][k] = (work.h[k][c] - (work.diag[k][c] - a[c]) * work.uk[k][c]) / a[c] -
                   (r_au[c] - r_atu[c]) * work.grad_p_old[c][k];
    }
  });

  // 3. Rhie-Chow face fluxes of HbyA, interpolated with the skewness correction of the
  // velocity: the gradient of u, not of HbyA, so that the rAtU grad p part of HbyA cancels the
  // pressure term of the flux exactly as in the plain Rhie-Chow form (a uniform flow with a
  // linear pressure stays exact on any mesh).
  FaceScalarField& phi_hbya = work.phi_hbya;
  std::vector<double>& ddt_coefficient = work.ddt_coefficient;
  if (transient) {
    parallel_for(nc, [&](int c) {
      ddt_coefficient[c] = work.rho_alpha_old[c] * m.cell_volumes[c] / (time_step * a[c]);
    });
  }
  // Inlined at both of parallel_for's loops (gcc would call it per face: a face is some 30 ns).
  parallel_for(
      ni, [&](int f) __attribute__((always_inline)) {
        const Vec3& s = m.face_area_vectors[f];
        const double ra = rho * alpha_f[f];
        double value = ra * dot(interpolate_corrected(m, hbya, grad_u, dim, f), s);
        // Majumdar (1988): the converged flux must not depend on the relaxation factor.
        if (lambda < 1.0) {
          value += (1.0 - lambda) *
                   (flux_prev[f] - ra * dot(interpolate_corrected(m, u_prev, grad_u, dim, f), s));
        }
        if (transient) {
          const double w = m.face_weights[f];
          const double c_f =
              w * ddt_coefficient[m.owner[f]] + (1.0 - w) * ddt_coefficient[m.neighbour[f]];
          const double u_old_n = flux_old_[f] / (rho * alpha_old_f[f]);
          const double correction = u_old_n - dot(interpolate_vector(m, u_old_, f), s);
          // Limited as OpenFOAM's ddtCouplingCoeff: where the old face flux and the old cell
          // velocities disagree strongly, the correction would decouple them at small steps.
          const double coupling =
              1.0 - std::min(std::abs(correction) / (std::abs(u_old_n) + 1e-300), 1.0);
          value += ra * c_f * coupling * correction;
        }
        phi_hbya[f] = value;
      });
  for (std::size_t p = 0; p < boundaries_.size(); ++p) {
    const mesh::Patch& patch = m.patches[p];
    const bool fixed_p = boundaries_[p]->fixes_pressure();
    for (int f = patch.start; f < patch.end(); ++f) {
      const Vec3& s = m.face_area_vectors[f];
      const Vec3 v = fixed_p ? hbya[m.owner[f]] : boundary_velocity(f);
      // A given velocity is superficial (alpha = 1 outside the bed), as in initialise_flux().
      phi_hbya[f] = rho * (fixed_p ? alpha_f[f] : 1.0) * dot(v, s);
    }
  }

  // The net mass outflow of HbyA and the accumulation: the right-hand side of the pressure
  // equation.
  std::vector<double>& divergence = work.divergence;
  std::ranges::fill(divergence, 0.0);
  detail::gather_antisymmetric(m, phi_hbya, divergence);
  if (transient) {
    parallel_for(nc, [&](int c) {
      divergence[c] += m.cell_volumes[c] * (work.rho_alpha[c] - work.rho_alpha_old[c]) / time_step;
    });
  }
}

FlowIterationReport FlowSolver::iterate(double time_step) {
  const mesh::Mesh& m = *mesh_;
  const int nc = m.n_cells();
  const int nf = m.n_faces();
  const int dim = m.dimension;
  const double rho = fluid_.density;
  const bool transient = time_step > 0.0;
  time_step_ = time_step;
  FlowIterationReport report;
  Workspace& work = work_;

  // Face void fraction and effective viscosity alpha mu_eff (Eq. 19).
  interpolate(m, alpha_, work.alpha_f);
  interpolate(m, alpha_old_, work.alpha_old_f);
  const FaceScalarField& alpha_f = work.alpha_f;
  FaceScalarField& gamma = work.gamma;
  parallel_for(nf, [&](int f) { gamma[f] = alpha_f[f] * mu_eff_[f]; });
  CellScalarField& rho_alpha = work.rho_alpha;
  CellScalarField& rho_alpha_old = work.rho_alpha_old;
  parallel_for(nc, [&](int c) {
    rho_alpha[c] = rho * alpha_[c];
    rho_alpha_old[c] = rho * alpha_old_[c];
  });

  // Gradients of the old iterate.
  std::array<CellScalarField, 3>& uk = work.uk;
  std::array<CellVectorField, 3>& grad_u = work.grad_u;
  for (int k = 0; k < dim; ++k) {
    velocity_boundary(k);
    component_into(u_, k, uk[k]);
    velocity_gradient_->compute(uk[k], velocity_bc_[k].face_values(m, uk[k]), grad_u[k]);
  }
  CellVectorField& grad_p_old = work.grad_p_old;
  pressure_gradient_->compute(p_, pressure_bc_.face_values(m, p_), grad_p_old);
  work.u_prev = u_;
  work.flux_prev = flux_;

  // 1. Momentum predictor, assembled.
  std::array<std::vector<double>, 3>& diag = work.diag;
  assemble_momentum();
  for (int k = 0; k < dim; ++k) {
    report.momentum_residual = std::max(report.momentum_residual, momentum_[k].residual);
  }

  // 2. One diagonal for all components (the component differences of the boundary
  // coefficients move into H), rAU = V / a_P and the SIMPLEC rAtU = V / (a_P - sum |a_N|):
  // all from the assembled momentum matrices, before their solves.
  std::vector<double>& a = work.a;
  std::vector<double>& sum_off = work.sum_off;
  std::vector<double>& r_au = work.r_au;
  std::vector<double>& r_atu = work.r_atu;
  std::ranges::fill(sum_off, 0.0);
  detail::gather_internal_sides(m, momentum_[0].system.upper, momentum_[0].system.lower, sum_off);
  parallel_for(nc, [&](int c) {
    a[c] = 0.0;
    for (int k = 0; k < dim; ++k) a[c] += diag[k][c] / dim;
    r_au[c] = m.cell_volumes[c] / a[c];
    const double a_t = a[c] + sum_off[c];  // a_P - sum |a_N| (the a_N are negative)
    r_atu[c] = a_t > 1e-12 * a[c] ? m.cell_volumes[c] / a_t : r_au[c];
  });

  // The pressure equation's matrix, Laplacian coefficient alpha_f rho rAtU_f, assembled with
  // the pressure of the start of the iteration (grad_p_old) for the first corrector.
  FaceScalarField& gamma_p = work.gamma_p;
  interpolate(m, r_atu, gamma_p);
  parallel_for(nf, [&](int f) { gamma_p[f] *= rho * alpha_f[f]; });
  LinearSystem& system = work.system;
  CellVectorField& grad_p = work.grad_p;
  grad_p = grad_p_old;
  const auto assemble_pressure = [&] {
    system.clear();
    add_diffusion(m, gamma_p, pressure_bc_, grad_p, system);
    if (!pressure_fixed_somewhere_) {
      // Fix the level in cell 0 (OpenFOAM's setReference); harmless to continuity because the
      // system is consistent: the column sums of the Neumann Laplacian and the net boundary
      // flux vanish, so the solution keeps p_0 = 0 exactly.
      system.diag[0] *= 2.0;  // source += diag * p_ref with p_ref = 0
    }
    pattern_.fill(system, matrix_);
  };
  assemble_pressure();

  // 3. Side by side: one thread factorises the pressure matrix (a direct solver's
  // factorisation, the largest serial piece of the step) while the other solves the momentum
  // components and builds the right-hand side of the pressure equation from them.
  std::exception_ptr prepare_failure, predict_failure;
  FaceScalarField& phi_hbya = work.phi_hbya;
  std::vector<double>& divergence = work.divergence;
  CellVectorField& hbya = work.hbya;
  const auto predict = [&] {
    for (int k = 0; k < dim; ++k) {
      solve_momentum(k, momentum_[k]);
      report.momentum_iterations += momentum_[k].iterations;
      report.momentum_final_residual =
          std::max(report.momentum_final_residual, momentum_[k].final_residual);
    }
    flux_of_hbya(transient, time_step);
  };
  // The two side by side, each one's exception kept (none may leave a parallel region); on
  // one thread in the same order (core/parallel.hpp).
  const auto prepare_kept = [&] {
    try {
      pressure_solver_->prepare(matrix_, "pressure");
    } catch (...) {
      prepare_failure = std::current_exception();
    }
  };
  const auto predict_kept = [&] {
    try {
      predict();
    } catch (...) {
      predict_failure = std::current_exception();
    }
  };
  if (team_would_share()) {
#pragma omp parallel sections num_threads(2)
    {
#pragma omp section
      prepare_kept();
#pragma omp section
      predict_kept();
    }
  } else {
    prepare_kept();
    predict_kept();
  }
  if (predict_failure) std::rethrow_exception(predict_failure);
  if (prepare_failure) std::rethrow_exception(prepare_failure);

  // 4. Pressure equation, with non-orthogonal correctors: the later ones reassemble with the
  // new pressure's gradient (the same matrix, a new explicit part of the source).
  if (settings_.pressure_relaxation < 1.0) work.p_prev = p_;
  for (int corrector = 0; corrector <= settings_.non_orthogonal_correctors; ++corrector) {
    if (corrector > 0) {
      pressure_gradient_->compute(p_, pressure_bc_.face_values(m, p_), grad_p);
      assemble_pressure();
    }
    parallel_for(nc, [&](int c) { system.source[c] -= divergence[c]; });
    if (corrector == 0) report.pressure_residual = system.normalised_residual(m, p_);
    work.x = Eigen::Map<const Vector>(p_.data(), nc);
    work.b = Eigen::Map<const Vector>(system.source.data(), nc);
    report.pressure_iterations +=
        pressure_solver_->solve(matrix_, work.b, work.x, "pressure").iterations;
    Eigen::Map<Vector>(p_.data(), nc) = work.x;
    if (settings_.report_final_residuals) {
      report.pressure_final_residual =
          std::max(report.pressure_final_residual, system.normalised_residual(m, p_));
    }
  }
  // Mass fluxes from the pressure matrix's own face coefficients (with the gradient used in the
  // last assembly), so that the cell balances are the pressure equation's residual.
  FaceScalarField& pressure_flux = work.pressure_flux;
  diffusive_flux(m, gamma_p, pressure_bc_, p_, grad_p, pressure_flux);
  parallel_for(nf, [&](int f) { flux_[f] = phi_hbya[f] - pressure_flux[f]; });

  if (settings_.pressure_relaxation < 1.0) {
    for (int c = 0; c < nc; ++c) {
      p_[c] = work.p_prev[c] + settings_.pressure_relaxation * (p_[c] - work.p_prev[c]);
    }
  }

  // 5. Velocity correction.
  CellVectorField& grad_p_new = work.grad_p_new;
  pressure_gradient_->compute(p_, pressure_bc_.face_values(m, p_), grad_p_new);
  parallel_for(nc, [&](int c) {
    for (int k = 0; k < dim; ++k) u_[c][k] = hbya[c][k] - r_atu[c] * grad_p_new[c][k];
  });
  report.continuity_error = continuity_error();
  report_ = report;
  return report;
}

double FlowSolver::continuity_error() const {
  const mesh::Mesh& m = *mesh_;
  const int nc = m.n_cells();
  // The cell balances by a gather (no allocation: the workspace's divergence is free again),
  // then the sums in a fixed order.
  std::vector<double>& balance = balance_;
  std::ranges::fill(balance, 0.0);
  detail::gather_antisymmetric(m, flux_, balance);
  double total = 0.0;
  for (int f = 0; f < m.n_faces(); ++f) total += std::abs(flux_[f]);
  if (time_step_ > 0.0) {
    for (int c = 0; c < nc; ++c) {
      const double accumulation =
          m.cell_volumes[c] * fluid_.density * (alpha_[c] - alpha_old_[c]) / time_step_;
      balance[c] += accumulation;
      total += std::abs(accumulation);
    }
  }
  double imbalance = 0.0;
  for (double b : balance) imbalance += std::abs(b);
  return imbalance / (total + 1e-300);
}

int FlowSolver::solve_steady(double tolerance, int max_iterations) {
  for (int i = 0; i < max_iterations; ++i) {
    const FlowIterationReport r = iterate(0.0);
    if (!std::isfinite(r.momentum_residual)) {
      throw RunError(fmt::format("cfd: steady flow diverged at iteration {}", i + 1));
    }
    if (i > 0 && r.momentum_residual < tolerance) return i + 1;
  }
  throw RunError(
      fmt::format("cfd: steady flow not converged in {} iterations (momentum "
                  "residual {:.3e}, tolerance {:.1e})",
                  max_iterations, report_.momentum_residual, tolerance));
}

void FlowSolver::begin_time_step() {
  u_old_ = u_;
  flux_old_ = flux_;
  alpha_old_ = alpha_last_step_;
  alpha_last_step_ = alpha_;
}

void FlowSolver::advance(double time_step, int outer) {
  begin_time_step();
  for (int i = 0; i < outer; ++i) iterate(time_step);
}

void FlowSolver::restore_flux(const FaceScalarField& flux) {
  if (flux.size() != flux_.size()) throw Error("cfd: restored mass flux has the wrong size");
  flux_ = flux;
  flux_old_ = flux_;
  alpha_old_ = alpha_;
  alpha_last_step_ = alpha_;
}

}  // namespace ember::cfd
