#include "cfd/boundary_condition.hpp"

#include <fmt/format.h>

#include <array>

#include "core/error.hpp"

namespace ember::cfd {

std::vector<double> BoundaryCoefficients::face_values(const mesh::Mesh& m,
                                                      std::span<const double> phi) const {
  const int ni = m.n_internal_faces();
  std::vector<double> values(m.n_boundary_faces());
  for (int b = 0; b < m.n_boundary_faces(); ++b) {
    values[b] = value_internal[b] * phi[m.owner[ni + b]] + value_boundary[b];
  }
  return values;
}

double boundary_delta(const mesh::Mesh& m, int face) {
  const Vec3& s = m.face_area_vectors[face];
  return m.face_areas[face] / dot(s, m.face_deltas[face]);
}

namespace {

// ---- scalar conditions ----

class FixedValue final : public ScalarBoundaryCondition {
 public:
  explicit FixedValue(ScalarBoundarySpec s) : spec_(std::move(s)) {}
  bool fixes_value() const override { return true; }
  void coefficients(const mesh::Mesh& m, const mesh::Patch& patch, std::span<const double>,
                    BoundaryCoefficients& out) const override {
    for (int f = patch.start; f < patch.end(); ++f) {
      const double v = spec_.profile ? spec_.profile(m.face_centres[f]) : spec_.value;
      out.set_fixed_value(f - m.n_internal_faces(), boundary_delta(m, f), v);
    }
  }

 private:
  ScalarBoundarySpec spec_;
};

class FixedGradient final : public ScalarBoundaryCondition {
 public:
  explicit FixedGradient(ScalarBoundarySpec s) : spec_(std::move(s)) {}
  bool fixes_value() const override { return false; }
  void coefficients(const mesh::Mesh& m, const mesh::Patch& patch, std::span<const double>,
                    BoundaryCoefficients& out) const override {
    for (int f = patch.start; f < patch.end(); ++f) {
      const double g = spec_.profile ? spec_.profile(m.face_centres[f]) : spec_.value;
      out.set_fixed_gradient(f - m.n_internal_faces(), boundary_delta(m, f), g);
    }
  }

 private:
  ScalarBoundarySpec spec_;
};

std::unique_ptr<ScalarBoundaryCondition> make_zero_gradient(const ScalarBoundarySpec& s) {
  ScalarBoundarySpec zero = s;
  zero.value = 0.0;
  zero.profile = nullptr;
  return std::make_unique<FixedGradient>(zero);
}

template <class T>
std::unique_ptr<ScalarBoundaryCondition> make_scalar(const ScalarBoundarySpec& s) {
  return std::make_unique<T>(s);
}

struct ScalarEntry {
  std::string_view name;
  std::unique_ptr<ScalarBoundaryCondition> (*make)(const ScalarBoundarySpec&);
};
const std::array<ScalarEntry, 3> kScalarBoundaries{{
    {"fixed_value", make_scalar<FixedValue>},
    {"zero_gradient", make_zero_gradient},
    {"fixed_gradient", make_scalar<FixedGradient>},
}};

// ---- flow conditions ----

// Velocity given on the face: inlet (uniform or profile) and wall (its own velocity).
class GivenVelocity final : public FlowBoundaryCondition {
 public:
  explicit GivenVelocity(FlowBoundarySpec s) : spec_(std::move(s)) {}
  void velocity_coefficients(const mesh::Mesh& m, const mesh::Patch& patch, std::span<const Vec3>,
                             int k, BoundaryCoefficients& out) const override {
    for (int f = patch.start; f < patch.end(); ++f) {
      const Vec3 u =
          spec_.velocity_profile ? spec_.velocity_profile(m.face_centres[f]) : spec_.velocity;
      out.set_fixed_value(f - m.n_internal_faces(), boundary_delta(m, f), u[k]);
    }
  }

 private:
  FlowBoundarySpec spec_;
};

// u_b = u_P - (u_P . n) n (Moukalled et al. Sec. 15.6, symmetry): component k is implicit in
// u_P,k with coefficient 1 - n_k^2, the other components enter explicitly.
class Slip final : public FlowBoundaryCondition {
 public:
  explicit Slip(const FlowBoundarySpec&) {}
  void velocity_coefficients(const mesh::Mesh& m, const mesh::Patch& patch, std::span<const Vec3> u,
                             int k, BoundaryCoefficients& out) const override {
    const int ni = m.n_internal_faces();
    for (int f = patch.start; f < patch.end(); ++f) {
      const Vec3 n = m.face_area_vectors[f] * (1.0 / m.face_areas[f]);
      const Vec3& up = u[m.owner[f]];
      double others = 0.0;
      for (int j = 0; j < 3; ++j) {
        if (j != k) others += n[j] * up[j];
      }
      const int b = f - ni;
      const double delta = boundary_delta(m, f);
      out.value_internal[b] = 1.0 - n[k] * n[k];
      out.value_boundary[b] = -n[k] * others;
      out.gradient_internal[b] = -n[k] * n[k] * delta;
      out.gradient_boundary[b] = out.value_boundary[b] * delta;
    }
  }
};

class PressureOutlet final : public FlowBoundaryCondition {
 public:
  explicit PressureOutlet(const FlowBoundarySpec& s) : pressure_(s.pressure) {}
  void velocity_coefficients(const mesh::Mesh& m, const mesh::Patch& patch, std::span<const Vec3>,
                             int, BoundaryCoefficients& out) const override {
    for (int f = patch.start; f < patch.end(); ++f) {
      out.set_fixed_gradient(f - m.n_internal_faces(), boundary_delta(m, f), 0.0);
    }
  }
  bool fixes_pressure() const override { return true; }
  double pressure() const override { return pressure_; }
  bool fixes_velocity() const override { return false; }

 private:
  double pressure_;
};

template <class T>
std::unique_ptr<FlowBoundaryCondition> make_flow(const FlowBoundarySpec& s) {
  return std::make_unique<T>(s);
}

struct FlowEntry {
  std::string_view name;
  std::unique_ptr<FlowBoundaryCondition> (*make)(const FlowBoundarySpec&);
};
const std::array<FlowEntry, 4> kFlowBoundaries{{
    {"velocity_inlet", make_flow<GivenVelocity>},
    {"no_slip_wall", make_flow<GivenVelocity>},
    {"slip", make_flow<Slip>},
    {"pressure_outlet", make_flow<PressureOutlet>},
}};

}  // namespace

std::vector<std::string> scalar_boundary_names() {
  std::vector<std::string> names;
  for (const auto& e : kScalarBoundaries) names.emplace_back(e.name);
  return names;
}

std::unique_ptr<ScalarBoundaryCondition> make_scalar_boundary(const ScalarBoundarySpec& spec) {
  for (const auto& e : kScalarBoundaries) {
    if (e.name == spec.type) return e.make(spec);
  }
  throw InputError(fmt::format("cfd: unknown boundary condition '{}' on patch '{}'; valid: {}",
                               spec.type, spec.patch, fmt::join(scalar_boundary_names(), ", ")));
}

std::vector<std::string> flow_boundary_names() {
  std::vector<std::string> names;
  for (const auto& e : kFlowBoundaries) names.emplace_back(e.name);
  return names;
}

std::unique_ptr<FlowBoundaryCondition> make_flow_boundary(const FlowBoundarySpec& spec) {
  for (const auto& e : kFlowBoundaries) {
    if (e.name == spec.type) return e.make(spec);
  }
  throw InputError(fmt::format("cfd: unknown flow boundary '{}' on patch '{}'; valid: {}",
                               spec.type, spec.patch, fmt::join(flow_boundary_names(), ", ")));
}

}  // namespace ember::cfd
