// Boundary-condition and convection-scheme registries and the coefficient form of the
// conditions (boundary_condition.hpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cfd/boundary_condition.hpp"
#include "cfd/convection_scheme.hpp"
#include "cfd/simplec.hpp"
#include "core/error.hpp"
#include "mesh/mesh_builder.hpp"

namespace ember::cfd {
namespace {

using ::testing::HasSubstr;

TEST(BoundaryConditions, UnknownTypesListTheValidOnes) {
  try {
    (void)make_flow_boundary({"inlet", "inflow"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'inflow' on patch 'inlet'"));
    EXPECT_THAT(e.what(), HasSubstr("velocity_inlet, no_slip_wall, slip, pressure_outlet"));
  }
  try {
    (void)make_scalar_boundary({"tube", "robin"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("fixed_value, zero_gradient, fixed_gradient"));
  }
  try {
    (void)make_convection_scheme("quick");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("upwind, central, linear_upwind"));
  }
}

TEST(BoundaryConditions, FixedValueAndZeroGradientCoefficients) {
  const mesh::Mesh m = mesh::make_rectangle_mesh(4, 2, 2.0, 1.0);
  BoundaryCoefficients bc(m);
  const mesh::Patch& left = m.patch("left");
  make_scalar_boundary({"left", "fixed_value", 7.0})->coefficients(m, left, {}, bc);
  const std::vector<double> phi(m.n_cells(), 1.0);
  for (int f = left.start; f < left.end(); ++f) {
    const int b = f - m.n_internal_faces();
    EXPECT_DOUBLE_EQ(bc.value_internal[b] * 1.0 + bc.value_boundary[b], 7.0);
    // (7 - 1) / (dx / 2) with dx = 0.5
    EXPECT_DOUBLE_EQ(bc.gradient_internal[b] * 1.0 + bc.gradient_boundary[b], 24.0);
  }
  const mesh::Patch& top = m.patch("top");
  make_scalar_boundary({"top", "zero_gradient"})->coefficients(m, top, {}, bc);
  for (int f = top.start; f < top.end(); ++f) {
    const int b = f - m.n_internal_faces();
    EXPECT_DOUBLE_EQ(bc.value_internal[b], 1.0);
    EXPECT_DOUBLE_EQ(bc.gradient_internal[b] + bc.gradient_boundary[b], 0.0);
  }
}

// Slip: the face velocity is the cell velocity less its normal part, component by component.
TEST(BoundaryConditions, SlipRemovesTheNormalComponent) {
  // A rotated square: boundary normals not aligned with the axes.
  mesh::Mesh m = mesh::make_rectangle_mesh(3, 3, 1.0, 1.0);
  const double c = std::cos(0.4), s = std::sin(0.4);
  for (Vec3& p : m.points) p = Vec3{{c * p[0] - s * p[1], s * p[0] + c * p[1], 0.0}};
  mesh::compute_geometry(m);
  std::vector<Vec3> u(m.n_cells(), Vec3{{0.3, -1.1, 0.0}});
  auto slip = make_flow_boundary({"right", "slip"});
  const mesh::Patch& right = m.patch("right");
  std::array<BoundaryCoefficients, 2> bc{BoundaryCoefficients(m), BoundaryCoefficients(m)};
  for (int k = 0; k < 2; ++k) slip->velocity_coefficients(m, right, u, k, bc[k]);
  for (int f = right.start; f < right.end(); ++f) {
    const int b = f - m.n_internal_faces();
    Vec3 ub{};
    for (int k = 0; k < 2; ++k) ub[k] = bc[k].value_internal[b] * u[0][k] + bc[k].value_boundary[b];
    EXPECT_NEAR(dot(ub, m.face_area_vectors[f]), 0.0, 1e-14);
    const Vec3 n = m.face_area_vectors[f] * (1.0 / m.face_areas[f]);
    const Vec3 tangent{{-n[1], n[0], 0.0}};
    EXPECT_NEAR(dot(ub, tangent), dot(u[0], tangent), 1e-14);
  }
}

// The three schemes' face values (convection_scheme.hpp) on one stencil.
TEST(ConvectionSchemes, FaceValues) {
  FaceStencil s;
  s.phi_upwind = 2.0;
  s.phi_downwind = 4.0;
  s.weight_upwind = 0.75;
  s.grad_upwind = Vec3{{1.0, -2.0, 0.0}};
  s.to_face = Vec3{{0.1, 0.2, 0.0}};
  EXPECT_DOUBLE_EQ(make_convection_scheme("upwind")->face_value(s), 2.0);
  EXPECT_DOUBLE_EQ(make_convection_scheme("central")->face_value(s), 2.5);
  EXPECT_DOUBLE_EQ(make_convection_scheme("linear_upwind")->face_value(s), 2.0 + 0.1 - 0.4);
  // Bounded: the linear-upwind value 1.7 lies below both cells, so it is clipped to 2; inside
  // the range it is the linear-upwind value.
  const auto bounded = make_convection_scheme("bounded_linear_upwind");
  EXPECT_DOUBLE_EQ(bounded->face_value(s), 2.0);
  s.grad_upwind = Vec3{{1.0, 2.0, 0.0}};
  EXPECT_DOUBLE_EQ(bounded->face_value(s), 2.0 + 0.1 + 0.4);
  s.grad_upwind = Vec3{{10.0, 10.0, 0.0}};
  EXPECT_DOUBLE_EQ(bounded->face_value(s), 4.0);
}

// Every patch needs exactly one condition, on a patch that exists.
TEST(FlowSolver, BoundaryListIsChecked) {
  const mesh::Mesh m = mesh::make_rectangle_mesh(4, 4, 1.0, 1.0);
  const FluidProperties fluid{1.0, 0.01};
  std::vector<FlowBoundarySpec> specs{
      {"bottom", "no_slip_wall"}, {"right", "no_slip_wall"}, {"top", "no_slip_wall"}};
  try {
    FlowSolver solver(m, fluid, specs);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no boundary condition for patch 'left'"));
  }
  specs.push_back({"inlet", "velocity_inlet"});
  try {
    FlowSolver solver(m, fluid, specs);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown patch 'inlet'; patches: bottom, right, top, left"));
  }
  specs.back() = {"left", "no_slip_wall"};
  FlowSettings settings;
  settings.velocity_relaxation = 1.5;
  EXPECT_THROW(FlowSolver(m, fluid, specs, settings), InputError);
}

}  // namespace
}  // namespace ember::cfd
