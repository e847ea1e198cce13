// Verification of the scalar transport equation: steady heat conduction with a manufactured
// solution and the order of the convection schemes on a smoothly advected field, both on
// unstructured triangles; an unsteady conduction mode for the implicit Euler step.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>
#include <numbers>

#include "cfd/scalar_transport.hpp"
#include "cfd_test_util.hpp"

namespace ember::cfd {
namespace {

using std::numbers::pi;
using testing::fitted_order;
using testing::load;
using testing::mean_cell_size;

std::vector<ScalarBoundarySpec> fixed_everywhere(std::function<double(const Vec3&)> exact) {
  std::vector<ScalarBoundarySpec> specs;
  for (const char* name : {"bottom", "right", "top", "left"}) {
    specs.push_back({name, "fixed_value", 0.0, exact});
  }
  return specs;
}

double l2_error(const mesh::Mesh& m, const std::vector<double>& phi,
                const std::function<double(const Vec3&)>& exact) {
  double e = 0.0, area = 0.0;
  for (int c = 0; c < m.n_cells(); ++c) {
    const double d = phi[c] - exact(m.cell_centres[c]);
    e += d * d * m.cell_volumes[c];
    area += m.cell_volumes[c];
  }
  return std::sqrt(e / area);
}

// -k lap T = q on the unit square with T = sin(pi x) sin(pi y) + x + y / 2 (so the boundary
// values are not zero), q = 2 pi^2 k sin(pi x) sin(pi y): the method of manufactured solutions
// (Roache 2002). The least-squares gradients and the over-relaxed non-orthogonal correction
// should give second order on triangles (Jasak 1996, Sec. 3.3.1.3).
TEST(HeatConduction, ManufacturedSolutionConvergesAtSecondOrder) {
  const double k = 2.0;
  auto exact = [](const Vec3& x) {
    return std::sin(pi * x[0]) * std::sin(pi * x[1]) + x[0] + 0.5 * x[1];
  };
  std::vector<double> h, error;
  for (double size : {0.1, 0.05, 0.025}) {
    const mesh::Mesh m = load("square.geo", {{"cell_size", size}});
    ScalarTransport t(m, fixed_everywhere(exact));
    std::vector<double> gamma(m.n_faces(), k), q(m.n_cells());
    for (int c = 0; c < m.n_cells(); ++c) {
      const Vec3& x = m.cell_centres[c];
      q[c] = 2.0 * pi * pi * k * std::sin(pi * x[0]) * std::sin(pi * x[1]);
    }
    ScalarEquationTerms terms;
    terms.diffusivity = gamma;
    terms.source_explicit = q;
    t.solve_steady(terms, 1e-9, 50);
    h.push_back(mean_cell_size(m));
    error.push_back(l2_error(m, t.values(), exact));
  }
  const double order = fitted_order(h, error);
  std::cout << "heat conduction L2 errors " << error[0] << " " << error[1] << " " << error[2]
            << ", order " << order << "\n";
  EXPECT_GT(order, 1.8);
  EXPECT_LT(error.back(), 1e-3);
}

// Pure advection by the uniform velocity (1, 0.5) across the unit square: phi is constant along
// the lines y - x / 2 = const, phi = sin(2 pi (y - x / 2)) given on the inflow sides (left,
// bottom), zero gradient on the outflow sides. The first-order upwind scheme should converge at
// order 1 and the gradient-reconstructed linear upwind scheme at order 2 (Moukalled et al. Sec.
// 11.4; Ferziger & Peric Sec. 4.4).
double advection_order(const std::string& scheme, std::vector<double>& error) {
  const Vec3 velocity{{1.0, 0.5, 0.0}};
  auto exact = [](const Vec3& x) { return std::sin(2.0 * pi * (x[1] - 0.5 * x[0])); };
  std::vector<double> h;
  for (double size : {0.04, 0.02, 0.01}) {
    const mesh::Mesh m = load("square.geo", {{"cell_size", size}});
    std::vector<ScalarBoundarySpec> specs{{"left", "fixed_value", 0.0, exact},
                                          {"bottom", "fixed_value", 0.0, exact},
                                          {"right", "zero_gradient"},
                                          {"top", "zero_gradient"}};
    ScalarTransportSettings settings;
    settings.convection = scheme;
    ScalarTransport t(m, specs, settings);
    std::vector<double> flux(m.n_faces());
    for (int f = 0; f < m.n_faces(); ++f) flux[f] = dot(velocity, m.face_area_vectors[f]);
    ScalarEquationTerms terms;
    terms.mass_flux = flux;
    t.solve_steady(terms, 1e-8, 200);
    h.push_back(mean_cell_size(m));
    double e = 0.0, area = 0.0;
    for (int c = 0; c < m.n_cells(); ++c) {
      e += std::abs(t.values()[c] - exact(m.cell_centres[c])) * m.cell_volumes[c];
      area += m.cell_volumes[c];
    }
    error.push_back(e / area);
  }
  return fitted_order(h, error);
}

TEST(ConvectionSchemes, UpwindIsFirstOrder) {
  std::vector<double> error;
  const double order = advection_order("upwind", error);
  std::cout << "upwind L1 errors " << error[0] << " " << error[1] << " " << error[2] << ", order "
            << order << "\n";
  EXPECT_GT(order, 0.8);
  EXPECT_LT(order, 1.2);
}

TEST(ConvectionSchemes, LinearUpwindIsSecondOrder) {
  std::vector<double> error;
  const double order = advection_order("linear_upwind", error);
  std::cout << "linear_upwind L1 errors " << error[0] << " " << error[1] << " " << error[2]
            << ", order " << order << "\n";
  EXPECT_GT(order, 1.8);
}

// Unsteady conduction, T = exp(-2 pi^2 a t) sin(pi x) sin(pi y) with T = 0 on the sides: the
// implicit Euler step is first order in time (Ferziger & Peric Sec. 6.2.1), so halving dt
// halves the error once the spatial error is small against it.
TEST(HeatConduction, ImplicitEulerIsFirstOrderInTime) {
  const double a = 1.0;
  const double end_time = 0.05;
  const mesh::Mesh m = load("square.geo", {{"cell_size", 0.025}});
  auto initial = [](const Vec3& x) { return std::sin(pi * x[0]) * std::sin(pi * x[1]); };
  std::vector<double> dts, error;
  for (int steps : {5, 10, 20}) {
    ScalarTransport t(m, fixed_everywhere([](const Vec3&) { return 0.0; }));
    for (int c = 0; c < m.n_cells(); ++c) t.values()[c] = initial(m.cell_centres[c]);
    std::vector<double> gamma(m.n_faces(), a), rho(m.n_cells(), 1.0);
    ScalarEquationTerms terms;
    terms.diffusivity = gamma;
    terms.rho_alpha = rho;
    terms.rho_alpha_old = rho;
    terms.time_step = end_time / steps;
    for (int s = 0; s < steps; ++s) t.advance(terms, 2);
    const double decay = std::exp(-2.0 * pi * pi * a * end_time);
    dts.push_back(terms.time_step);
    error.push_back(l2_error(m, t.values(), [&](const Vec3& x) { return decay * initial(x); }));
  }
  const double order = fitted_order(dts, error);
  std::cout << "unsteady conduction L2 errors " << error[0] << " " << error[1] << " " << error[2]
            << ", order in time " << order << "\n";
  EXPECT_GT(order, 0.85);
  EXPECT_LT(order, 1.15);
}

// A pass that skips the residual before its solve (ScalarEquationTerms::residual false, as
// k-epsilon's and the transient energy's passes do) solves the same system: the same field to
// the bit, and NaN in place of the residual.
TEST(HeatConduction, PassWithoutTheResidualSolvesTheSameSystem) {
  const mesh::Mesh m = load("square.geo", {{"cell_size", 0.05}});
  std::vector<double> gamma(m.n_faces(), 1.0), rho(m.n_cells(), 1.0);
  std::array<std::vector<double>, 2> result;
  std::array<double, 2> residual{};
  for (int with : {0, 1}) {
    ScalarTransport t(m, fixed_everywhere([](const Vec3& x) { return x[0] + 0.5 * x[1]; }));
    for (int c = 0; c < m.n_cells(); ++c) t.values()[c] = std::sin(pi * m.cell_centres[c][0]);
    ScalarEquationTerms terms;
    terms.diffusivity = gamma;
    terms.rho_alpha = rho;
    terms.rho_alpha_old = rho;
    terms.time_step = 1e-3;
    terms.residual = with == 1;
    t.store_old();
    residual[with] = t.iterate(terms);
    result[with] = t.values();
  }
  EXPECT_TRUE(std::isnan(residual[0]));
  EXPECT_GT(residual[1], 0.0);
  EXPECT_EQ(result[0], result[1]);
}

}  // namespace
}  // namespace ember::cfd
