// Boundary conditions, each behind one interface per family, in the coefficient form of
// OpenFOAM's fvPatchField (Moukalled et al. 2016, Sec. 8.6): on boundary face f of cell P
//   face value       phi_b     = value_internal * phi_P + value_boundary
//   normal gradient  dphi/dn_b = gradient_internal * phi_P + gradient_boundary   (n outward)
// so that convection (phi_b) and diffusion (dphi/dn) are assembled by the same loop for every
// condition. The normal gradient uses the owner-to-face distance normal to the face,
// 1 / (n . (x_f - x_P)).
//
// Scalar family (registry in boundary_condition.cpp):
//   fixed_value      phi_b = value (or profile(x_f))
//   zero_gradient    dphi/dn = 0
//   fixed_gradient   dphi/dn = value
// Flow family (velocity and pressure together, one type per patch):
//   velocity_inlet   u_b given (uniform `velocity` or `velocity_profile(x_f)`); p zero gradient
//   no_slip_wall     u_b = wall velocity (`velocity`, zero by default: a lid moves it); p z.g.
//   slip             u_b . n = 0, tangential zero gradient (symmetry plane); p zero gradient
//   pressure_outlet  p_b = `pressure`, u zero gradient (no backflow treatment yet)
// Usage (YAML, when the case file grows a gas block):
//   boundaries: {inlet: {type: velocity_inlet, velocity: [0, 1.2]}, outlet: {type:
//   pressure_outlet, pressure: 0}, walls: {type: no_slip_wall}}
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/vec.hpp"
#include "mesh/mesh.hpp"

namespace ember::cfd {

// Coefficients for every boundary face, indexed by face - n_internal_faces().
struct BoundaryCoefficients {
  std::vector<double> value_internal, value_boundary, gradient_internal, gradient_boundary;

  BoundaryCoefficients() = default;
  explicit BoundaryCoefficients(const mesh::Mesh& m)
      : value_internal(m.n_boundary_faces()),
        value_boundary(m.n_boundary_faces()),
        gradient_internal(m.n_boundary_faces()),
        gradient_boundary(m.n_boundary_faces()) {}

  void set_fixed_value(int b, double delta, double value) {
    value_internal[b] = 0.0;
    value_boundary[b] = value;
    gradient_internal[b] = -delta;
    gradient_boundary[b] = delta * value;
  }
  void set_fixed_gradient(int b, double delta, double gradient) {
    value_internal[b] = 1.0;
    value_boundary[b] = gradient / delta;
    gradient_internal[b] = 0.0;
    gradient_boundary[b] = gradient;
  }
  // Boundary face values phi_b for the cell values phi.
  [[nodiscard]] std::vector<double> face_values(const mesh::Mesh& m,
                                                std::span<const double> phi) const;
};

// 1 / (n . (x_f - x_P)) of boundary face f.
[[nodiscard]] double boundary_delta(const mesh::Mesh& m, int face);

// ---- scalar family -------------------------------------------------------------------------

struct ScalarBoundarySpec {
  std::string patch;
  std::string type;  // fixed_value | zero_gradient | fixed_gradient
  double value = 0.0;
  std::function<double(const Vec3&)> profile{};  // optional, overrides value
};

class ScalarBoundaryCondition {
 public:
  virtual ~ScalarBoundaryCondition() = default;
  // Whether the face value is known (then it is a point of the least-squares gradient).
  [[nodiscard]] virtual bool fixes_value() const = 0;
  virtual void coefficients(const mesh::Mesh& m, const mesh::Patch& patch,
                            std::span<const double> phi, BoundaryCoefficients& out) const = 0;
};

[[nodiscard]] std::unique_ptr<ScalarBoundaryCondition> make_scalar_boundary(
    const ScalarBoundarySpec& spec);
[[nodiscard]] std::vector<std::string> scalar_boundary_names();

// ---- flow family ---------------------------------------------------------------------------

struct FlowBoundarySpec {
  std::string patch;
  std::string type;  // velocity_inlet | no_slip_wall | slip | pressure_outlet
  Vec3 velocity{};
  double pressure = 0.0;
  std::function<Vec3(const Vec3&)> velocity_profile{};  // optional, overrides velocity
};

class FlowBoundaryCondition {
 public:
  virtual ~FlowBoundaryCondition() = default;
  // Coefficients of velocity component `k`; `u` the current cell velocities (the slip
  // condition couples the components through the normal and takes the others explicitly).
  virtual void velocity_coefficients(const mesh::Mesh& m, const mesh::Patch& patch,
                                     std::span<const Vec3> u, int k,
                                     BoundaryCoefficients& out) const = 0;
  // Fixed pressure (the mass flux then follows from the pressure equation); otherwise the mass
  // flux is fixed by the velocity condition and the pressure has zero normal gradient.
  [[nodiscard]] virtual bool fixes_pressure() const { return false; }
  [[nodiscard]] virtual double pressure() const { return 0.0; }
  // Whether the velocity on the face is known (least-squares gradient point).
  [[nodiscard]] virtual bool fixes_velocity() const { return true; }
};

[[nodiscard]] std::unique_ptr<FlowBoundaryCondition> make_flow_boundary(
    const FlowBoundarySpec& spec);
[[nodiscard]] std::vector<std::string> flow_boundary_names();

}  // namespace ember::cfd
