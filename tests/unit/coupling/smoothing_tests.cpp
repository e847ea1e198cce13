// Diffusion smoothing of the particle fields (coupling/smoothing.hpp; Sun & Xiao 2015): what it
// keeps (the integral, a uniform field), the width of its kernel, and the void fraction it gives
// on cells smaller than a particle.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>
#include <span>
#include <utility>
#include <vector>

#include "cfd/boundary_condition.hpp"
#include "cfd/discretisation.hpp"
#include "cfd/linear_system.hpp"
#include "core/error.hpp"
#include "coupling/smoothing.hpp"
#include "coupling/void_fraction.hpp"
#include "dem/insertion.hpp"
#include "mesh/gmsh_reader.hpp"
#include "mesh/mesh_builder.hpp"

namespace ember::coupling {
namespace {

double integral(const mesh::Mesh& m, const std::vector<double>& phi) {
  double total = 0;
  for (int c = 0; c < m.n_cells(); ++c) total += m.cell_volumes[c] * phi[c];
  return total;
}

// On the unstructured quick-bed mesh (its walls and the tube bound the kernel): the integral of a
// random field is kept to round-off (the face fluxes cancel in pairs, none leaves through a
// boundary), and a uniform field comes back as it was.
TEST(CellSmoothing, KeepsTheIntegralAndUniformFields) {
  const auto mesh =
      mesh::load_mesh(std::filesystem::path(EMBER_SOURCE_DIR) / "cases/quick/bed_with_tube.geo");
  const CellSmoothing smoothing(mesh, 2e-3);
  CellSmoothing::Work work;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> phi(static_cast<std::size_t>(mesh.n_cells()));
  for (double& v : phi) v = u(rng) < 0.1 ? u(rng) : 0.0;  // sparse, as particles in cells
  const double before = integral(mesh, phi);
  smoothing.smooth(phi, work);
  EXPECT_NEAR(integral(mesh, phi), before, 1e-13 * before);
  std::vector<double> uniform(phi.size(), 0.42);
  smoothing.smooth(uniform, work);
  for (double v : uniform) ASSERT_NEAR(v, 0.42, 1e-13);
}

// Four and five fields at once give the bits of the fields one at a time; and two callers with
// their own work spaces may smooth at once (the coupled step smooths the solids fraction on the
// DEM's thread while the gas's thread smooths the sources): the object holds no state of a solve.
TEST(CellSmoothing, FieldsAtOnceAndConcurrentCallsMatchOneByOne) {
  const auto mesh =
      mesh::load_mesh(std::filesystem::path(EMBER_SOURCE_DIR) / "cases/quick/bed_with_tube.geo");
  const CellSmoothing smoothing(mesh, 2e-3);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::array<std::vector<double>, 4> together, alone;
  for (auto& field : together) {
    field.resize(static_cast<std::size_t>(mesh.n_cells()));
    for (double& v : field) v = u(rng);
  }
  alone = together;
  CellSmoothing::Work work;
  for (auto& field : alone) smoothing.smooth(field, work);
  const std::array<std::span<double>, 4> spans{together[0], together[1], together[2], together[3]};
  smoothing.smooth(spans, work);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(together[k], alone[k]) << "field " << k;
  // Five fields: a panel of four and one of one, in one work space.
  std::array<std::vector<double>, 5> five{alone[0], alone[1], alone[2], alone[3], together[0]};
  std::array<std::vector<double>, 5> five_alone = five;
  for (auto& field : five_alone) smoothing.smooth(field, work);
  const std::array<std::span<double>, 5> five_spans{five[0], five[1], five[2], five[3], five[4]};
  smoothing.smooth(five_spans, work);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(five[k], five_alone[k]) << "field " << k;
  // A field of the wrong length: an error, not a read past the end.
  std::vector<double> short_field(5, 1.0);
  const std::array<std::span<double>, 1> wrong{short_field};
  EXPECT_THROW(smoothing.smooth(wrong, work), Error);
  // Two threads, each its own field and work, at the same time.
  std::array<std::vector<double>, 2> concurrent{alone[0], alone[1]};
  std::array<std::vector<double>, 2> expected{alone[0], alone[1]};
  for (auto& field : expected) smoothing.smooth(field, work);
  std::array<CellSmoothing::Work, 2> own;
#pragma omp parallel for num_threads(2)
  for (int k = 0; k < 2; ++k) {
    for (int repeat = 0; repeat < 20; ++repeat) {
      std::vector<double> copy = concurrent[static_cast<std::size_t>(k)];
      smoothing.smooth(copy, own[static_cast<std::size_t>(k)]);
      if (repeat == 19) concurrent[static_cast<std::size_t>(k)] = copy;
    }
  }
  EXPECT_EQ(concurrent[0], expected[0]);
  EXPECT_EQ(concurrent[1], expected[1]);
}

// The smoothed field solves the system the header states, (V - L^2 lap) phi~ = V phi with
// L^2 = sigma^2 / 2 and no flux through the boundary, assembled here on its own: checks the
// solve (its permutation, factor and order) against the matrix itself.
TEST(CellSmoothing, SolvesTheImplicitDiffusionStep) {
  const auto mesh =
      mesh::load_mesh(std::filesystem::path(EMBER_SOURCE_DIR) / "cases/quick/bed_with_tube.geo");
  const double sigma = 2e-3;
  const CellSmoothing smoothing(mesh, sigma);
  cfd::BoundaryCoefficients no_flux(mesh);
  for (int f = mesh.n_internal_faces(); f < mesh.n_faces(); ++f) {
    no_flux.set_fixed_gradient(f - mesh.n_internal_faces(), cfd::boundary_delta(mesh, f), 0.0);
  }
  cfd::LinearSystem system(mesh);
  const std::vector<double> gamma(static_cast<std::size_t>(mesh.n_faces()), 0.5 * sigma * sigma);
  cfd::add_diffusion(mesh, gamma, no_flux, {}, system);
  for (int c = 0; c < mesh.n_cells(); ++c) system.diag[c] += mesh.cell_volumes[c];
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto n = static_cast<std::size_t>(mesh.n_cells());
  std::array<std::vector<double>, 3> fields;
  for (auto& field : fields) {
    field.resize(n);
    for (double& v : field) v = u(rng) < 0.2 ? u(rng) : 0.0;
  }
  const std::array<std::vector<double>, 3> given = fields;
  CellSmoothing::Work work;
  const std::array<std::span<double>, 3> spans{fields[0], fields[1], fields[2]};
  smoothing.smooth(spans, work);
  std::vector<double> product(n);
  for (std::size_t k = 0; k < 3; ++k) {
    system.multiply(mesh, fields[k], product);
    double scale = 0, worst = 0;
    for (std::size_t c = 0; c < n; ++c) {
      const double rhs = mesh.cell_volumes[c] * given[k][c];
      scale = std::max(scale, std::abs(rhs));
      worst = std::max(worst, std::abs(product[c] - rhs));
    }
    EXPECT_LT(worst, 1e-12 * scale) << "field " << k;
  }
}

// The kernel's width: (1 - L^2 lap)^-1 has the Fourier symbol 1 / (1 + L^2 k^2), whose second
// moment is 2 L^2 in each direction; the five-point Laplacian of a uniform grid has the same
// one exactly ((2 - 2 cos kh) / h^2 = k^2 + O(k^4)). So a unit amount put in one cell far from
// the walls spreads with a variance of sigma^2 = 2 L^2 along x and along y, and no covariance.
TEST(CellSmoothing, PointSourceSpreadsWithTheGivenWidth) {
  const double width = 0.1, sigma = 4e-3;
  const auto mesh = mesh::make_rectangle_mesh(160, 160, width, width);
  const CellSmoothing smoothing(mesh, sigma);
  CellSmoothing::Work work;
  std::vector<double> phi(static_cast<std::size_t>(mesh.n_cells()), 0.0);
  int source = 0;  // the cell whose centre is nearest the middle
  for (int c = 0; c < mesh.n_cells(); ++c) {
    const auto d = [&](int k) {
      return std::hypot(mesh.cell_centres[k][0] - 0.05, mesh.cell_centres[k][1] - 0.05);
    };
    if (d(c) < d(source)) source = c;
  }
  phi[source] = 1.0 / mesh.cell_volumes[source];
  smoothing.smooth(phi, work);
  const Vec3 x0 = mesh.cell_centres[source];
  double mass = 0, xx = 0, yy = 0, xy = 0;
  for (int c = 0; c < mesh.n_cells(); ++c) {
    const double w = mesh.cell_volumes[c] * phi[c];
    const double dx = mesh.cell_centres[c][0] - x0[0], dy = mesh.cell_centres[c][1] - x0[1];
    mass += w;
    xx += w * dx * dx;
    yy += w * dy * dy;
    xy += w * dx * dy;
  }
  EXPECT_NEAR(mass, 1.0, 1e-12);
  EXPECT_NEAR(std::sqrt(xx), sigma, 1e-3 * sigma);
  EXPECT_NEAR(std::sqrt(yy), sigma, 1e-3 * sigma);
  EXPECT_NEAR(xy, 0.0, 1e-6 * sigma * sigma);
}

// A hexagonal layer of touching 1 mm beads over cells of 0.25 mm, a quarter of a bead: the cell
// shares alone give void fractions scattered far from the layer's (each of a particle's 16
// sample points is a sixteenth of it in a cell a sixteenth of its area); smoothed, they give the
// layer's own, 1 - (pi d^3 / 6) / (sqrt(3) / 2 d^2 d) = 1 - pi / (3 sqrt 3) = 0.3954 (Eq. 20
// with the cell depth d), on average to 0.1% away from the layer's edges. The sample points'
// pattern beats with the lattice, so single cells stay off by up to 3% at a width of 2 mm and
// 1.5% at 3 mm (measured 2.8% and 1.3%).
TEST(CellSmoothing, VoidFractionOfCellsSmallerThanABeadIsTheBedsOwn) {
  const double d = 1e-3, r = 0.5 * d, side = 0.04;
  const auto mesh = mesh::make_rectangle_mesh(160, 160, side, side);
  const CellLocator locator(mesh, 1.25e-3);
  dem::ParticleStore2 p;
  const double m = dem::sphere_mass(r, 2600);
  std::int64_t id = 0;
  for (int row = 0; r + row * d * std::sqrt(3.0) / 2 < side; ++row) {
    const double y = r + row * d * std::sqrt(3.0) / 2;
    for (double x = (row % 2 == 0 ? r : d); x + r <= side + 1e-12; x += d) {
      p.add(id++, {{x, y}}, r, m, dem::sphere_inertia(m, r), m * 800, 273);
    }
  }
  const double expected = 1.0 - std::numbers::pi / (3.0 * std::sqrt(3.0));
  // Cells at least 10 mm from the layer's edges, where the kernel (tails exp(-r / L)) no longer
  // sees them.
  const auto inner = [&](int c) {
    const Vec3& x = mesh.cell_centres[c];
    return std::min({x[0], x[1], side - x[0], side - x[1]}) >= 10e-3;
  };
  for (const auto& [width, worst_allowed] : {std::pair{0.0, 1.0}, {2e-3, 0.03}, {3e-3, 0.015}}) {
    VoidFraction vf(mesh, locator, {d, 0.0, 16, width});
    vf.compute(p);
    double mean = 0, worst = 0;
    int count = 0;
    for (int c = 0; c < mesh.n_cells(); ++c) {
      if (!inner(c)) continue;
      const double a = vf.unbounded_void_fraction(c);
      mean += a;
      worst = std::max(worst, std::abs(a - expected));
      ++count;
    }
    mean /= count;
    ASSERT_GT(count, 6000);
    std::printf("width %g m: mean void fraction %.5f (layer %.5f), worst cell off by %.4f\n", width,
                mean, expected, worst);
    if (width == 0) {
      EXPECT_GT(worst, 0.2);  // the shares alone: noise of the cell size
    } else {
      EXPECT_NEAR(mean, expected, 1e-3 * expected);
      EXPECT_LT(worst, worst_allowed * expected);
    }
  }
}

}  // namespace
}  // namespace ember::coupling
