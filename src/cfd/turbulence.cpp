#include "cfd/turbulence.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

#include "cfd/scalar_transport.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"

namespace ember::cfd {

double production_per_turbulent_viscosity(const std::array<Vec3, 3>& grad, int dim,
                                          bool kato_launder) {
  double s2 = 0.0, w2 = 0.0;
  for (int a = 0; a < dim; ++a) {
    for (int b = 0; b < dim; ++b) {
      const double sab = 0.5 * (grad[a][b] + grad[b][a]);
      const double wab = 0.5 * (grad[a][b] - grad[b][a]);
      s2 += 2.0 * sab * sab;
      w2 += 2.0 * wab * wab;
    }
  }
  return kato_launder ? std::sqrt(s2 * w2) : s2;
}

double log_law_u_plus(double y_plus, double kappa, double e) {
  return std::log(e * y_plus) / kappa;
}

double log_law_switch_y_plus(double kappa, double e) {
  // The wall loops ask for the same constants on every face: remember the last answer (50
  // logarithms otherwise, per face and step).
  thread_local double last_kappa = -1.0, last_e = -1.0, last_y = 0.0;
  if (kappa == last_kappa && e == last_e) return last_y;
  // Fixed point of y+ = ln(E y+) / kappa; the map contracts (derivative 1 / (kappa y+) < 1/4).
  double y = 11.0;
  for (int i = 0; i < 50; ++i) y = log_law_u_plus(y, kappa, e);
  last_kappa = kappa;
  last_e = e;
  last_y = y;
  return y;
}

double wall_function_u_plus(double y_plus, double kappa, double e) {
  return y_plus < log_law_switch_y_plus(kappa, e) ? y_plus : log_law_u_plus(y_plus, kappa, e);
}

double wall_function_viscosity(double mu, double y_plus, double kappa, double e) {
  if (y_plus <= 0.0) return mu;
  return mu * y_plus / wall_function_u_plus(y_plus, kappa, e);
}

double wall_function_epsilon(double k, double y, double c_mu, double kappa) {
  return std::pow(c_mu, 0.75) * std::pow(k, 1.5) / (kappa * y);
}

InletTurbulence inlet_turbulence(double speed, double intensity, double length_scale, double c_mu) {
  const double ui = speed * intensity;
  const double k = 1.5 * ui * ui;
  return {k, std::pow(c_mu, 0.75) * std::pow(k, 1.5) / length_scale};
}

double jayatilleke_p(double prandtl, double prandtl_turbulent) {
  const double r = prandtl / prandtl_turbulent;
  return 9.24 * (std::pow(r, 0.75) - 1.0) * (1.0 + 0.28 * std::exp(-0.007 * r));
}

double thermal_wall_function_t_plus(double y_plus, double prandtl, double prandtl_turbulent,
                                    double kappa, double e) {
  // The same constants on every wall face: keep the last P and sublayer edge.
  thread_local std::array<double, 4> last_inputs{-1.0, -1.0, -1.0, -1.0};
  thread_local double p = 0.0, y = 0.0;
  const std::array<double, 4> inputs{prandtl, prandtl_turbulent, kappa, e};
  if (inputs != last_inputs) {
    p = jayatilleke_p(prandtl, prandtl_turbulent);
    // Thermal sublayer edge: Pr y = Pr_t (ln(E y)/kappa + P), by fixed-point iteration on the
    // log side (as OpenFOAM's alphatJayatillekeWallFunction does for yPlusTherm).
    y = 11.0;
    for (int i = 0; i < 50; ++i) {
      y = std::max(1.0, prandtl_turbulent * (log_law_u_plus(y, kappa, e) + p) / prandtl);
    }
    last_inputs = inputs;
  }
  return y_plus < y ? prandtl * y_plus : prandtl_turbulent * (log_law_u_plus(y_plus, kappa, e) + p);
}

namespace {

// Wall faces of the turbulence conditions: face, owner, normal distance y.
struct WallFace {
  int face;
  int cell;
  double y;
};

std::vector<WallFace> wall_faces(const mesh::Mesh& m,
                                 const std::vector<TurbulenceBoundarySpec>& specs) {
  std::vector<WallFace> walls;
  for (const TurbulenceBoundarySpec* s : specs_by_patch(m, specs)) {
    if (s->type != "wall") continue;
    const mesh::Patch& patch = m.patch(s->patch);
    for (int f = patch.start; f < patch.end(); ++f) {
      walls.push_back({f, m.owner[f], 1.0 / boundary_delta(m, f)});
    }
  }
  return walls;
}

// Velocity of the owner relative to the wall, tangential part.
double tangential_slip(const FlowSolver& flow, int face, int cell) {
  const mesh::Mesh& m = flow.mesh();
  const Vec3 n = m.face_area_vectors[face] * (1.0 / m.face_areas[face]);
  Vec3 du = flow.velocity()[cell] - flow.boundary_velocity(face);
  du -= n * dot(du, n);
  return std::sqrt(dot(du, du));
}

// Wall shear stress per boundary face (zero off the walls): the wall face's effective viscosity
// (the wall function's, in a turbulent flow) times the tangential slip over the wall distance.
std::vector<double> shear_stress_at(const FlowSolver& flow, const std::vector<WallFace>& walls) {
  const mesh::Mesh& m = flow.mesh();
  std::vector<double> tau(m.n_boundary_faces(), 0.0);
  for (const WallFace& w : walls) {
    tau[w.face - m.n_internal_faces()] =
        flow.effective_viscosity()[w.face] * tangential_slip(flow, w.face, w.cell) / w.y;
  }
  return tau;
}

void check_types(const mesh::Mesh& m, const std::vector<TurbulenceBoundarySpec>& specs) {
  constexpr std::array<std::string_view, 4> kTypes{"inlet", "outlet", "symmetry", "wall"};
  for (const TurbulenceBoundarySpec* s : specs_by_patch(m, specs)) {
    if (std::find(kTypes.begin(), kTypes.end(), s->type) == kTypes.end()) {
      throw InputError(
          fmt::format("cfd: unknown turbulence boundary '{}' on patch '{}'; valid: inlet, outlet, "
                      "symmetry, wall",
                      s->type, s->patch));
    }
  }
}

class Laminar final : public TurbulenceModel {
 public:
  Laminar(const mesh::Mesh& m, const FluidProperties& fluid,
          const std::vector<TurbulenceBoundarySpec>& specs)
      : mu_(fluid.viscosity), mu_t_(m.n_cells(), 0.0), walls_(wall_faces(m, specs)) {
    check_types(m, specs);
  }
  void initialise(double, double) override {}
  void correct(FlowSolver& flow, double) override {
    std::fill(flow.effective_viscosity().begin(), flow.effective_viscosity().end(), mu_);
  }
  void begin_time_step() override {}
  void restore(const CellScalarField&, const CellScalarField&) override {}
  const CellScalarField& turbulent_viscosity() const override { return mu_t_; }
  const CellScalarField& k() const override { return empty_; }
  const CellScalarField& epsilon() const override { return empty_; }
  void thermal_wall_diffusivity(double, double, std::span<double>) const override {}
  std::vector<double> wall_shear_stress(const FlowSolver& flow) const override {
    return shear_stress_at(flow, walls_);
  }

 private:
  double mu_;
  CellScalarField mu_t_, empty_;
  std::vector<WallFace> walls_;
};

std::vector<ScalarBoundarySpec> scalar_specs(const std::vector<TurbulenceBoundarySpec>& specs,
                                             const KEpsilonConstants& c, bool epsilon) {
  std::vector<ScalarBoundarySpec> out;
  for (const TurbulenceBoundarySpec& s : specs) {
    if (s.type == "inlet") {
      const InletTurbulence in = inlet_turbulence(s.speed, s.intensity, s.length_scale, c.c_mu);
      out.push_back({s.patch, "fixed_value", epsilon ? in.epsilon : in.k, nullptr});
    } else {
      // Walls: zero gradient for k (Launder & Spalding); for epsilon the wall cells are fixed,
      // so the face condition does not matter and zero gradient keeps the wall flux out.
      out.push_back({s.patch, "zero_gradient", 0.0, nullptr});
    }
  }
  return out;
}

class KEpsilon final : public TurbulenceModel {
 public:
  KEpsilon(const mesh::Mesh& m, const FluidProperties& fluid,
           const std::vector<TurbulenceBoundarySpec>& specs, const TurbulenceSettings& settings,
           bool kato_launder = false)
      : kato_launder_(kato_launder),
        mesh_(&m),
        fluid_(fluid),
        settings_(settings),
        k_(m, scalar_specs(specs, settings.constants, false),
           {"upwind", settings.solver, settings.relaxation, "k", settings.report_final_residuals}),
        eps_(m, scalar_specs(specs, settings.constants, true),
             {"upwind", settings.solver, settings.relaxation, "epsilon",
              settings.report_final_residuals}),
        mu_t_(m.n_cells(), 0.0),
        walls_(wall_faces(m, specs)) {
    check_types(m, specs);
    initialise(1e-4, 1e-4);
  }

  void initialise(double k, double epsilon) override {
    std::fill(k_.values().begin(), k_.values().end(), std::max(k, settings_.k_min));
    std::fill(eps_.values().begin(), eps_.values().end(), std::max(epsilon, settings_.epsilon_min));
    update_viscosity();
  }

  void begin_time_step() override {
    k_.store_old();
    eps_.store_old();
  }

  void restore(const CellScalarField& k, const CellScalarField& epsilon) override {
    if (k.size() != k_.values().size() || epsilon.size() != eps_.values().size()) {
      throw Error("k-epsilon: restored fields have the wrong size");
    }
    k_.values() = k;
    eps_.values() = epsilon;
    update_viscosity();
  }

  void correct(FlowSolver& flow, double time_step) override {
    const mesh::Mesh& m = *mesh_;
    const KEpsilonConstants& c = settings_.constants;
    const int nc = m.n_cells();
    const int dim = m.dimension;
    const double rho = fluid_.density;
    const double mu = fluid_.viscosity;
    const CellScalarField& alpha = flow.void_fraction();
    CellScalarField& k = k_.values();
    CellScalarField& eps = eps_.values();

    // G_k = mu_t 2 S_ij S_ij (standard), or mu_t S Omega (Kato-Launder).
    Workspace& work = work_;
    work.resize(m);
    std::array<CellVectorField, 3>& grad = work.grad;
    flow.velocity_gradient(grad);
    CellScalarField& production = work.production;
    parallel_for(nc, [&](int i) {
      const std::array<Vec3, 3> g{grad[0][i], grad[1][i], dim > 2 ? grad[2][i] : Vec3{}};
      const double per_mu_t = production_per_turbulent_viscosity(g, dim, kato_launder_);
      // Production limiter (Menter 1994): G_k <= 10 rho eps, so that an impulsive start or
      // the shear between packed and open cells of a bed cannot run k away.
      production[i] = std::min(mu_t_[i] * per_mu_t, settings_.production_limit * rho * eps[i]);
    });
    // Wall cells: G_k from the wall shear and eps fixed, averaged over the cell's wall faces.
    std::vector<double>& wall_g = work.wall_g;
    std::vector<double>& wall_eps = work.wall_eps;
    std::vector<int>& wall_count = work.wall_count;
    std::ranges::fill(wall_g, 0.0);
    std::ranges::fill(wall_eps, 0.0);
    std::ranges::fill(wall_count, 0);
    const double cmu25 = std::pow(c.c_mu, 0.25);
    for (const WallFace& w : walls_) {
      const double uk = cmu25 * std::sqrt(k[w.cell]);
      const double y_plus = rho * uk * w.y / mu;
      const double tau = wall_function_viscosity(mu, y_plus, c.kappa, c.e) *
                         tangential_slip(flow, w.face, w.cell) / w.y;
      wall_g[w.cell] += tau * uk / (c.kappa * w.y);
      wall_eps[w.cell] += wall_function_epsilon(k[w.cell], w.y, c.c_mu, c.kappa);
      ++wall_count[w.cell];
    }
    for (int i = 0; i < nc; ++i) {
      if (wall_count[i] > 0) {
        production[i] = wall_g[i] / wall_count[i];
        wall_eps[i] /= wall_count[i];
      }
    }

    FaceScalarField& alpha_f = work.alpha_f;
    FaceScalarField& mu_t_f = work.mu_t_f;
    interpolate(m, alpha, alpha_f);
    interpolate(m, mu_t_, mu_t_f);
    CellScalarField& rho_alpha = work.rho_alpha;
    CellScalarField& rho_alpha_old = work.rho_alpha_old;
    parallel_for(nc, [&](int i) {
      rho_alpha[i] = rho * alpha[i];
      rho_alpha_old[i] = rho * flow.void_fraction_old()[i];
    });
    ScalarEquationTerms terms;
    terms.mass_flux = flow.mass_flux();
    terms.time_step = time_step;
    terms.rho_alpha = rho_alpha;
    terms.rho_alpha_old = rho_alpha_old;
    terms.residual = false;  // k's and epsilon's own residuals are not read (the flow's are)

    // Eq. 21: S = alpha G_k - alpha rho (eps/k) k, the sink implicit in k (Patankar Sec. 7.2).
    FaceScalarField& gamma = work.gamma;
    parallel_for(m.n_faces(), [&](int f) { gamma[f] = alpha_f[f] * (mu + mu_t_f[f] / c.sigma_k); });
    CellScalarField& s_e = work.s_e;
    CellScalarField& s_i = work.s_i;
    parallel_for(nc, [&](int i) {
      s_e[i] = alpha[i] * production[i];
      s_i[i] = alpha[i] * rho * eps[i] / k[i];
    });
    terms.diffusivity = gamma;
    terms.source_explicit = s_e;
    terms.source_implicit = s_i;
    k_.iterate(terms);

    // Eq. 22: S = alpha (eps/k) c1 G_k - alpha c2 rho (eps/k) eps. Wall cells are fixed by a
    // large source pair (Patankar Sec. 7.2's "fixed value in a cell"), scaled on the cell's
    // own coefficients so the system stays well conditioned.
    parallel_for(m.n_faces(),
                 [&](int f) { gamma[f] = alpha_f[f] * (mu + mu_t_f[f] / c.sigma_eps); });
    parallel_for(nc, [&](int i) {
      const double ratio = eps[i] / k[i];
      s_e[i] = alpha[i] * c.c1 * ratio * production[i];
      s_i[i] = alpha[i] * c.c2 * rho * ratio;
      if (wall_count[i] > 0) {
        const double big = 1e10 * (s_i[i] + rho * ratio + 1.0);
        s_i[i] = big;
        s_e[i] = big * wall_eps[i];
      }
    });
    eps_.iterate(terms);

    parallel_for(nc, [&](int i) {
      k[i] = std::max(k[i], settings_.k_min);
      eps[i] = std::max(eps[i], settings_.epsilon_min);
    });
    update_viscosity();

    // mu_eff on the faces; wall faces get the wall-function viscosity.
    FaceScalarField& mu_eff = flow.effective_viscosity();
    FaceScalarField& mu_t_new = work.mu_t_f;  // free again: the new mu_t on the faces
    interpolate(m, mu_t_, mu_t_new);
    parallel_for(m.n_faces(), [&](int f) { mu_eff[f] = mu + mu_t_new[f]; });
    for (const WallFace& w : walls_) {
      const double y_plus = rho * cmu25 * std::sqrt(k[w.cell]) * w.y / mu;
      mu_eff[w.face] = wall_function_viscosity(mu, y_plus, c.kappa, c.e);
    }
  }

  const CellScalarField& turbulent_viscosity() const override { return mu_t_; }
  const CellScalarField& k() const override { return k_.values(); }
  const CellScalarField& epsilon() const override { return eps_.values(); }

  void thermal_wall_diffusivity(double prandtl, double prandtl_turbulent,
                                std::span<double> gamma) const override {
    const KEpsilonConstants& c = settings_.constants;
    const double cmu25 = std::pow(c.c_mu, 0.25);
    for (const WallFace& w : walls_) {
      const double uk = cmu25 * std::sqrt(k_.values()[w.cell]);
      const double y_plus = fluid_.density * uk * w.y / fluid_.viscosity;
      const double t_plus =
          thermal_wall_function_t_plus(y_plus, prandtl, prandtl_turbulent, c.kappa, c.e);
      gamma[w.face] = fluid_.density * uk * w.y / t_plus;
    }
  }

  std::vector<double> wall_shear_stress(const FlowSolver& flow) const override {
    return shear_stress_at(flow, walls_);
  }
  std::vector<double> final_residuals() const override {
    return {k_.last_final_residual(), eps_.last_final_residual()};
  }

 private:
  void update_viscosity() {
    const double c_mu = settings_.constants.c_mu;
    parallel_for(mesh_->n_cells(), [&](int i) {
      const double kk = k_.values()[i];
      // Bounded by viscosity_ratio_limit * mu (as commercial codes do, 1e5 by default).
      mu_t_[i] = std::min(fluid_.density * c_mu * kk * kk / eps_.values()[i],
                          settings_.viscosity_ratio_limit * fluid_.viscosity);
    });
  }

  // correct()'s fields, kept from one step to the next (no allocation in the time loop).
  struct Workspace {
    std::array<CellVectorField, 3> grad;
    CellScalarField production, wall_g, wall_eps, rho_alpha, rho_alpha_old, s_e, s_i;
    std::vector<int> wall_count;
    FaceScalarField alpha_f, mu_t_f, gamma;
    void resize(const mesh::Mesh& m) {
      const auto nc = static_cast<std::size_t>(m.n_cells());
      for (CellScalarField* c :
           {&production, &wall_g, &wall_eps, &rho_alpha, &rho_alpha_old, &s_e, &s_i}) {
        c->resize(nc);
      }
      wall_count.resize(nc);
      for (FaceScalarField* f : {&alpha_f, &mu_t_f, &gamma}) {
        f->resize(static_cast<std::size_t>(m.n_faces()));
      }
    }
  };

  bool kato_launder_;  // production mu_t S Omega in place of mu_t S^2
  const mesh::Mesh* mesh_;
  FluidProperties fluid_;
  TurbulenceSettings settings_;
  ScalarTransport k_, eps_;
  CellScalarField mu_t_;
  std::vector<WallFace> walls_;
  Workspace work_;
};

struct TurbulenceEntry {
  std::string_view name;
  std::unique_ptr<TurbulenceModel> (*make)(const mesh::Mesh&, const FluidProperties&,
                                           const std::vector<TurbulenceBoundarySpec>&,
                                           const TurbulenceSettings&);
};
const std::array<TurbulenceEntry, 3> kTurbulenceModels{{
    {"laminar",
     [](const mesh::Mesh& m, const FluidProperties& f, const std::vector<TurbulenceBoundarySpec>& b,
        const TurbulenceSettings&) -> std::unique_ptr<TurbulenceModel> {
       return std::make_unique<Laminar>(m, f, b);
     }},
    {"k_epsilon",
     [](const mesh::Mesh& m, const FluidProperties& f, const std::vector<TurbulenceBoundarySpec>& b,
        const TurbulenceSettings& s) -> std::unique_ptr<TurbulenceModel> {
       return std::make_unique<KEpsilon>(m, f, b, s);
     }},
    {"k_epsilon_kato_launder",
     [](const mesh::Mesh& m, const FluidProperties& f, const std::vector<TurbulenceBoundarySpec>& b,
        const TurbulenceSettings& s) -> std::unique_ptr<TurbulenceModel> {
       return std::make_unique<KEpsilon>(m, f, b, s, true);
     }},
}};

}  // namespace

std::vector<std::string> turbulence_model_names() {
  std::vector<std::string> names;
  names.reserve(kTurbulenceModels.size());
  for (const auto& e : kTurbulenceModels) names.emplace_back(e.name);
  return names;
}

std::unique_ptr<TurbulenceModel> make_turbulence_model(
    const std::string& name, const mesh::Mesh& m, const FluidProperties& fluid,
    const std::vector<TurbulenceBoundarySpec>& boundaries, const TurbulenceSettings& settings) {
  for (const auto& e : kTurbulenceModels) {
    if (e.name == name) return e.make(m, fluid, boundaries, settings);
  }
  throw InputError(fmt::format("cfd: unknown turbulence model '{}'; valid: {}", name,
                               fmt::join(turbulence_model_names(), ", ")));
}

}  // namespace ember::cfd
