// Least-squares gradients and the finite-volume terms on a distorted mesh: both are exact for
// linear fields (Moukalled et al. 2016, Sec. 9.3 and Sec. 8.6).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "cfd/discretisation.hpp"
#include "cfd/gradient.hpp"
#include "cfd/linear_system.hpp"
#include "cfd/scalar_transport.hpp"
#include "cfd_unit_util.hpp"

namespace ember::cfd {
namespace {

double linear(const Vec3& x) { return 3.0 + 2.0 * x[0] - 5.0 * x[1]; }

TEST(LeastSquaresGradient, ExactForLinearFieldsWithAndWithoutBoundaryPoints) {
  const mesh::Mesh m = testing::distorted_mesh(8);
  std::vector<double> phi(m.n_cells()), phi_b(m.n_boundary_faces());
  for (int c = 0; c < m.n_cells(); ++c) phi[c] = linear(m.cell_centres[c]);
  for (int b = 0; b < m.n_boundary_faces(); ++b) {
    phi_b[b] = linear(m.face_centres[m.n_internal_faces() + b]);
  }
  for (char use : {char{1}, char{0}}) {
    LeastSquaresGradient ls(m, std::vector<char>(m.n_boundary_faces(), use));
    const std::vector<Vec3> g = ls.compute(phi, phi_b);
    for (const Vec3& gc : g) {
      EXPECT_NEAR(gc[0], 2.0, 1e-10);
      EXPECT_NEAR(gc[1], -5.0, 1e-10);
      EXPECT_EQ(gc[2], 0.0);
    }
  }
}

TEST(SparsityPattern, EigenMatrixMultipliesLikeTheLduSystem) {
  const mesh::Mesh m = testing::distorted_mesh(5);
  LinearSystem sys(m);
  for (int c = 0; c < m.n_cells(); ++c) sys.diag[c] = 10.0 + c;
  for (int f = 0; f < m.n_internal_faces(); ++f) {
    sys.upper[f] = -1.0 - 0.1 * f;
    sys.lower[f] = -2.0 + 0.05 * f;
  }
  SparsityPattern pattern(m);
  SparseMatrix a = pattern.make_matrix();
  pattern.fill(sys, a);
  std::vector<double> x(m.n_cells()), y(m.n_cells());
  for (int c = 0; c < m.n_cells(); ++c) x[c] = std::sin(1.0 + c);
  sys.multiply(m, x, y);
  const Vector ye = a * Eigen::Map<const Vector>(x.data(), m.n_cells());
  for (int c = 0; c < m.n_cells(); ++c) EXPECT_NEAR(ye[c], y[c], 1e-12);
}

// Steady conduction with a linear exact solution: the over-relaxed non-orthogonal correction
// (internal faces) and the skew correction of the boundary normal gradient, both with exact
// least-squares gradients, make the discrete solution exact on the distorted mesh.
TEST(Diffusion, LinearSolutionIsExactOnDistortedMesh) {
  const mesh::Mesh m = testing::distorted_mesh(10);
  std::vector<ScalarBoundarySpec> specs;
  for (const char* name : {"bottom", "right", "top", "left"}) {
    specs.push_back({name, "fixed_value", 0.0, linear});
  }
  ScalarTransport t(m, specs);
  std::vector<double> gamma(m.n_faces(), 1.5);
  ScalarEquationTerms terms;
  terms.diffusivity = gamma;
  t.solve_steady(terms, 1e-10, 100);
  double worst = 0.0;
  for (int c = 0; c < m.n_cells(); ++c) {
    worst = std::max(worst, std::abs(t.values()[c] - linear(m.cell_centres[c])));
  }
  EXPECT_LT(worst, 1e-8);
}

// One-dimensional conduction with a given heat flux: -k dT/dx = q at x = 0 (fixed_gradient
// dT/dn = q / k, n = -x), T = 1 at x = 1, zero gradient on the sides: T = 1 + q (1 - x) / k,
// linear, so exact on the distorted mesh.
TEST(Diffusion, FixedGradientConditionGivesTheLinearProfile) {
  const mesh::Mesh m = testing::distorted_mesh(10);
  const double k = 2.0, q = 3.0;
  std::vector<ScalarBoundarySpec> specs{{"left", "fixed_gradient", q / k},
                                        {"right", "fixed_value", 1.0},
                                        {"bottom", "zero_gradient"},
                                        {"top", "zero_gradient"}};
  ScalarTransport t(m, specs);
  std::vector<double> gamma(m.n_faces(), k);
  ScalarEquationTerms terms;
  terms.diffusivity = gamma;
  t.solve_steady(terms, 1e-10, 100);
  for (int c = 0; c < m.n_cells(); ++c) {
    EXPECT_NEAR(t.values()[c], 1.0 + q * (1.0 - m.cell_centres[c][0]) / k, 1e-7);
  }
}

// The face fluxes of diffusive_flux are the ones add_diffusion discretises: for any phi the
// matrix row equals minus the sum of the fluxes out of the cell (the pressure equation relies
// on this for mass conservation).
TEST(Diffusion, FaceFluxesMatchTheMatrixRows) {
  const mesh::Mesh m = testing::distorted_mesh(6);
  BoundaryCoefficients bc(m);
  for (int f = m.n_internal_faces(); f < m.n_faces(); ++f) {
    const int b = f - m.n_internal_faces();
    if (m.face_centres[f][0] > 1.0 - 1e-12) {
      bc.set_fixed_value(b, boundary_delta(m, f), 0.3);
    } else {
      bc.set_fixed_gradient(b, boundary_delta(m, f), 0.0);
    }
  }
  std::vector<double> phi(m.n_cells()), gamma(m.n_faces());
  std::vector<Vec3> grad(m.n_cells());
  for (int c = 0; c < m.n_cells(); ++c) {
    phi[c] = std::sin(1.0 + 3.0 * c);
    grad[c] = Vec3{{std::cos(2.0 * c), std::sin(0.5 * c), 0.0}};
  }
  for (int f = 0; f < m.n_faces(); ++f) gamma[f] = 1.0 + 0.1 * std::sin(f * 1.0);
  LinearSystem sys(m);
  add_diffusion(m, gamma, bc, grad, sys);
  std::vector<double> ax(m.n_cells()), flux(m.n_faces()), out(m.n_cells(), 0.0);
  sys.multiply(m, phi, ax);
  diffusive_flux(m, gamma, bc, phi, grad, flux);
  for (int f = 0; f < m.n_faces(); ++f) {
    out[m.owner[f]] += flux[f];
    if (f < m.n_internal_faces()) out[m.neighbour[f]] -= flux[f];
  }
  for (int c = 0; c < m.n_cells(); ++c) EXPECT_NEAR(ax[c] - sys.source[c], -out[c], 1e-12);
}

// Two fields sharing one term (the velocity components): one pass over the faces gives each
// system what the one-field call gives it, bit for bit, with other boundary conditions per field,
// a mass flux of both signs and every convection scheme (the face loop inlines the scheme's
// face value), and diffusion with and without the gradient correction.
TEST(Terms, FieldsSharingAMatrixGetTheOneFieldCallsBitForBit) {
  const mesh::Mesh m = testing::distorted_mesh(7);
  const int ni = m.n_internal_faces();
  std::array<BoundaryCoefficients, 2> bc{BoundaryCoefficients(m), BoundaryCoefficients(m)};
  for (int f = ni; f < m.n_faces(); ++f) {
    const int b = f - ni;
    bc[0].set_fixed_value(b, boundary_delta(m, f), 0.2 + 0.01 * b);
    if (m.face_centres[f][1] < 1e-12) {
      bc[1].set_fixed_value(b, boundary_delta(m, f), -0.4);
    } else {
      bc[1].set_fixed_gradient(b, boundary_delta(m, f), 0.1 * b);
    }
  }
  std::array<std::vector<double>, 2> phi;
  std::array<std::vector<Vec3>, 2> grad;
  for (int i = 0; i < 2; ++i) {
    phi[i].resize(m.n_cells());
    grad[i].resize(m.n_cells());
    for (int c = 0; c < m.n_cells(); ++c) {
      phi[i][c] = std::sin(1.0 + 3.0 * c + i);
      grad[i][c] = Vec3{{std::cos(2.0 * c - i), std::sin(0.5 * c + i), 0.0}};
    }
  }
  std::vector<double> flux(m.n_faces()), gamma(m.n_faces());
  for (int f = 0; f < m.n_faces(); ++f) {
    flux[f] = std::sin(0.7 * f);  // both signs
    gamma[f] = 1.0 + 0.1 * std::sin(1.0 * f);
  }
  const auto same = [](const LinearSystem& a, const LinearSystem& b) {
    return a.diag == b.diag && a.upper == b.upper && a.lower == b.lower && a.source == b.source;
  };
  for (const std::string& name : convection_scheme_names()) {
    const auto scheme = make_convection_scheme(name);
    std::array<LinearSystem, 2> alone{LinearSystem(m), LinearSystem(m)};
    std::array<LinearSystem, 2> shared{LinearSystem(m), LinearSystem(m)};
    std::array<FieldTerm, 2> fields;
    for (int i = 0; i < 2; ++i) {
      const std::span<const Vec3> g = i == 1 ? std::span<const Vec3>{} : grad[i];
      add_convection(m, flux, bc[i], *scheme, phi[i], grad[i], alone[i]);
      add_diffusion(m, gamma, bc[i], g, alone[i]);
      fields[i] = {phi[i], grad[i], &bc[i], &shared[i]};
    }
    add_convection(m, flux, *scheme, fields);
    fields[1].grad = {};  // the second field without the non-orthogonal correction
    add_diffusion(m, gamma, fields);
    for (int i = 0; i < 2; ++i) EXPECT_TRUE(same(alone[i], shared[i])) << name << " field " << i;
    EXPECT_FALSE(same(shared[0], shared[1]));  // the fields' own sources and boundaries
    EXPECT_EQ(shared[0].upper, shared[1].upper);
  }
}

}  // namespace
}  // namespace ember::cfd
