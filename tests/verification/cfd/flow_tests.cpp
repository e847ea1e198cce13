// Verification of the SIMPLEC flow solver on channel flows: plane Poiseuille flow on unstructured
// triangles (order of accuracy), porous flow with a linear momentum sink (the check the coupling
// relies on), and mass conservation after every iteration, steady and transient with a void
// fraction that varies in space and time.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <numbers>

#include "cfd/simplec.hpp"
#include "cfd_test_util.hpp"
#include "mesh/mesh_builder.hpp"

namespace ember::cfd {
namespace {

using testing::fitted_order;
using testing::load;
using testing::mean_cell_size;

constexpr double kHeight = 0.1;
constexpr double kLength = 0.4;
constexpr double kMeanVelocity = 1.0;

// Plane Poiseuille flow (e.g. White, Viscous Fluid Flow, Sec. 3.3): u = 6 U y (H - y) / H^2,
// dp/dx = -12 mu U / H^2. Given as the inlet profile, it is the exact solution in the whole
// channel (fully developed, zero-gradient outlet exact), so the error is the discretisation's.
double poiseuille(double y) {
  return 6.0 * kMeanVelocity * y * (kHeight - y) / (kHeight * kHeight);
}

// dp/dx from a least-squares line through the cell pressures (the boundary face pressures of a
// zero-gradient condition are extrapolations, half a cell short of the true value).
double fitted_slope(const mesh::Mesh& m, const std::vector<double>& p) {
  double sx = 0, sp = 0, sxx = 0, sxp = 0;
  const double n = m.n_cells();
  for (int c = 0; c < m.n_cells(); ++c) {
    const double x = m.cell_centres[c][0];
    sx += x;
    sp += p[c];
    sxx += x * x;
    sxp += x * p[c];
  }
  return (n * sxp - sx * sp) / (n * sxx - sx * sx);
}

std::vector<FlowBoundarySpec> channel_boundaries(const std::string& wall_type,
                                                 std::function<Vec3(const Vec3&)> inlet) {
  std::vector<FlowBoundarySpec> specs(3);
  specs[0] = {"inlet", "velocity_inlet", {}, 0.0, std::move(inlet)};
  specs[1] = {"outlet", "pressure_outlet", {}, 0.0, nullptr};
  specs[2] = {"walls", wall_type, {}, 0.0, nullptr};
  return specs;
}

TEST(Poiseuille, VelocityErrorFallsAtSecondOrderOnTriangles) {
  const FluidProperties fluid{1.0, 0.01};  // Re = U H / nu = 10
  std::vector<double> h, error;
  double pressure_gradient = 0.0;
  for (double size : {0.02, 0.01, 0.005}) {
    const mesh::Mesh m = load("channel.geo", {{"cell_size", size}});
    FlowSettings settings;
    settings.velocity_relaxation = 0.9;
    FlowSolver solver(m, fluid,
                      channel_boundaries("no_slip_wall",
                                         [](const Vec3& x) {
                                           return Vec3{{poiseuille(x[1]), 0.0, 0.0}};
                                         }),
                      settings);
    for (auto& u : solver.velocity()) u = Vec3{{kMeanVelocity, 0.0, 0.0}};
    solver.initialise_flux();
    const int iterations = solver.solve_steady(1e-8, 2000);
    double e = 0.0, area = 0.0;
    for (int c = 0; c < m.n_cells(); ++c) {
      const Vec3& x = m.cell_centres[c];
      const Vec3& u = solver.velocity()[c];
      const double du = u[0] - poiseuille(x[1]);
      e += (du * du + u[1] * u[1]) * m.cell_volumes[c];
      area += m.cell_volumes[c];
    }
    h.push_back(mean_cell_size(m));
    error.push_back(std::sqrt(e / area) / kMeanVelocity);
    pressure_gradient = fitted_slope(m, solver.pressure());
    std::cout << "Poiseuille " << m.n_cells() << " cells, " << iterations
              << " iterations, relative L2 velocity error " << error.back() << "\n";
  }
  const double order = fitted_order(h, error);
  const double exact_gradient = -12.0 * fluid.viscosity * kMeanVelocity / (kHeight * kHeight);
  std::cout << "Poiseuille fitted order " << order << "; dp/dx on the finest mesh "
            << pressure_gradient << ", exact " << exact_gradient << "\n";
  EXPECT_GT(order, 1.8);
  EXPECT_LT(error.back(), 2e-3);
  EXPECT_NEAR(pressure_gradient, exact_gradient, 0.01 * std::abs(exact_gradient));
}

// Uniform void fraction and a linear sink S = -beta u in a channel with slip walls: the inlet
// velocity U is superficial (the gas enters from outside the porous region), so the gas moves at
// u = U / alpha, uniform, and Eq. 19 reduces to -dp/dx - beta u = 0: dp / L = beta U / alpha
// exactly (Darcy's law in the form the drag coupling of Eq. 30 produces).
TEST(PorousFlow, LinearSinkGivesAnalyticPressureDrop) {
  const mesh::Mesh m = load("channel.geo", {{"cell_size", 0.02}});
  const double velocity = 0.5;
  const double beta = 200.0;
  FlowSettings settings;
  FlowSolver solver(m, {1.2, 1.8e-5},
                    channel_boundaries("slip",
                                       [&](const Vec3&) {
                                         return Vec3{{velocity, 0.0, 0.0}};
                                       }),
                    settings);
  std::ranges::fill(solver.void_fraction(), 0.45);
  std::ranges::fill(solver.momentum_source_coefficient(), beta);
  solver.initialise_flux();
  // A fixed number of iterations: for a uniform velocity the normalised residual (OpenFOAM's
  // scaling by the field's variation) sits at round-off level and cannot serve as the criterion.
  for (int i = 0; i < 300; ++i) solver.iterate();
  const double gradient = -fitted_slope(m, solver.pressure());
  const double interstitial = velocity / 0.45;
  const double expected = beta * interstitial;
  std::cout << std::setprecision(10) << "porous flow -dp/dx " << gradient << ", analytic "
            << expected << "\n";
  EXPECT_NEAR(gradient, expected, 0.01 * expected);
  // The cell velocities feel the jump from U outside to U / alpha inside at the inlet face; away
  // from it (beyond a quarter of the channel) the gas moves at U / alpha.
  const double length = m.bounding_box().max[0] - m.bounding_box().min[0];
  for (int c = 0; c < m.n_cells(); ++c) {
    if (m.cell_centres[c][0] - m.bounding_box().min[0] < 0.25 * length) continue;
    EXPECT_NEAR(solver.velocity()[c][0], interstitial, 1e-3 * interstitial) << c;
  }
}

// After every SIMPLEC iteration the face fluxes balance in every cell to the pressure solver's
// tolerance: the mass fluxes are built from the pressure matrix's own coefficients, so the cell
// imbalance is the solver's residual r, |r|_2 <= tol |b|_2. With |b|_2 <= |b|_1 <= 2 sum|F| and
// |r|_1 <= sqrt(n) |r|_2, the normalised error is below 2 sqrt(n) tol (here tol = 1e-10).
TEST(MassConservation, ContinuityErrorIsAtSolverToleranceEveryIteration) {
  const mesh::Mesh m = load("channel.geo", {{"cell_size", 0.02}});
  const double bound = 2.0 * std::sqrt(m.n_cells()) * 1e-10;
  FlowSolver solver(m, {1.0, 0.01}, channel_boundaries("no_slip_wall", [](const Vec3&) {
                      return Vec3{{kMeanVelocity, 0.0, 0.0}};
                    }));
  // A void fraction that varies in space (steady part) and in space and time (transient part):
  // d(alpha rho)/dt then enters the balance.
  auto alpha = [](const Vec3& x, double t) {
    return 0.7 + 0.2 * std::sin(10.0 * x[0] + 50.0 * t) * std::cos(20.0 * x[1]);
  };
  for (int c = 0; c < m.n_cells(); ++c) solver.void_fraction()[c] = alpha(m.cell_centres[c], 0.0);
  solver.initialise_flux();
  double worst = 0.0;
  for (int i = 0; i < 20; ++i) {
    const FlowIterationReport r = solver.iterate();
    EXPECT_LT(r.continuity_error, bound) << "steady iteration " << i;
    worst = std::max(worst, r.continuity_error);
  }
  const double dt = 1e-3;
  for (int step = 0; step < 10; ++step) {
    const double t = (step + 1) * dt;
    for (int c = 0; c < m.n_cells(); ++c) solver.void_fraction()[c] = alpha(m.cell_centres[c], t);
    solver.advance(dt, 3);
    EXPECT_LT(solver.continuity_error(), bound) << "time step " << step;
    worst = std::max(worst, solver.continuity_error());
  }
  std::cout << "mass conservation: largest continuity error " << worst << " (bound " << bound
            << ")\n";
}

// The momentum components are assembled side by side and the pressure matrix is factorised
// while they are solved (simplec.hpp, MomentumComponent); each piece's loops run on one thread
// or sum in a fixed order, so ten transient steps with a void fraction moving in space and time
// give the same velocity, pressure and face fluxes, bit for bit, on 1 and 2 threads, with the
// direct pressure solver (the factorisation ahead) and the lagged-Cholesky CG.
TEST(MassConservation, SameBitsOnOneAndTwoThreads) {
  const mesh::Mesh m = load("channel.geo", {{"cell_size", 0.02}});
  const auto run = [&](int threads, const std::string& pressure_solver) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    FlowSettings settings;
    settings.pressure_solver = {pressure_solver, 1e-10, 4000};
    settings.momentum_solver = {"bicgstab_diagonal", 1e-10, 1000};
    FlowSolver solver(m, {1.0, 0.01},
                      channel_boundaries("no_slip_wall",
                                         [](const Vec3&) {
                                           return Vec3{{kMeanVelocity, 0.0, 0.0}};
                                         }),
                      settings);
    for (int step = 0; step < 10; ++step) {
      for (int c = 0; c < m.n_cells(); ++c) {
        const Vec3& x = m.cell_centres[c];
        solver.void_fraction()[c] =
            0.7 + 0.2 * std::sin(10.0 * x[0] + 50.0 * step * 1e-3) * std::cos(20.0 * x[1]);
      }
      solver.advance(1e-3, 2);
    }
    omp_set_num_threads(saved);
    std::vector<double> state;
    for (const Vec3& u : solver.velocity()) state.insert(state.end(), {u[0], u[1]});
    state.insert(state.end(), solver.pressure().begin(), solver.pressure().end());
    state.insert(state.end(), solver.mass_flux().begin(), solver.mass_flux().end());
    return state;
  };
  for (const std::string solver : {"direct_ldlt", "cg_lagged_cholesky"}) {
    const std::vector<double> one = run(1, solver), two = run(2, solver);
    ASSERT_EQ(one.size(), two.size());
    std::size_t differences = 0;
    for (std::size_t k = 0; k < one.size(); ++k) differences += one[k] != two[k] ? 1 : 0;
    EXPECT_EQ(differences, 0U) << solver;
  }
}

// Transient mode with a void fraction that changes in time: alpha(t) uniform in space and
// linear in t in a channel with slip walls and superficial inlet velocity U (the inlet flux is
// rho U S). Eq. 18 reduces to alpha' + d(alpha u)/dx = 0, so alpha u(x, t) = U - x alpha'(t):
// linear in x, which the finite-volume fluxes represent exactly, and implicit Euler
// differentiates a linear alpha(t) exactly. The face fluxes must match rho (U - x alpha') S_x at
// every step, to 1e-5 of the inlet face flux (the least-squares stencils of the outlet corner
// cells differ).
TEST(TransientFlow, VoidFractionChangeDrivesTheAnalyticVelocity) {
  const mesh::Mesh m = mesh::make_rectangle_mesh(40, 4, 1.0, 0.1);
  const double inlet = 0.3, rho = 1.2, dt = 0.01, rate = -0.5;  // alpha' [1/s]
  std::vector<FlowBoundarySpec> specs{{"bottom", "slip"},
                                      {"right", "pressure_outlet"},
                                      {"top", "slip"},
                                      {"left", "velocity_inlet", Vec3{{inlet, 0.0, 0.0}}}};
  FlowSettings settings;
  settings.velocity_relaxation = 1.0;
  FlowSolver solver(m, {rho, 1.8e-5}, specs, settings);
  std::ranges::fill(solver.void_fraction(), 0.9);
  for (auto& u : solver.velocity()) u = Vec3{{inlet / 0.9, 0.0, 0.0}};
  solver.initialise_flux();
  double worst = 0.0;
  for (int step = 1; step <= 20; ++step) {
    const double alpha = 0.9 + rate * step * dt;
    std::ranges::fill(solver.void_fraction(), alpha);
    solver.advance(dt, 4);
    for (int f = 0; f < m.n_faces(); ++f) {
      const Vec3& s = m.face_area_vectors[f];
      const double x = m.face_centres[f][0];
      const double expected = rho * (inlet - x * rate) * s[0];
      worst = std::max(worst, std::abs(solver.mass_flux()[f] - expected));
    }
    EXPECT_LT(solver.continuity_error(), 1e-9) << "step " << step;
  }
  const double face_flux = rho * inlet * 0.1 / 4;
  std::cout << "transient void fraction: largest face mass-flux error " << worst / face_flux
            << " of the inlet face flux\n";
  EXPECT_LT(worst / face_flux, 1e-5);
}

}  // namespace
}  // namespace ember::cfd
