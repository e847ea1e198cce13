#include "cfd/convection_scheme.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>

#include "core/error.hpp"

namespace ember::cfd {
namespace {

class Upwind final : public ConvectionScheme {
 public:
  double face_value(const FaceStencil& s) const override { return s.phi_upwind; }
  bool is_upwind() const override { return true; }
};

class Central final : public ConvectionScheme {
 public:
  double face_value(const FaceStencil& s) const override {
    return s.weight_upwind * s.phi_upwind + (1.0 - s.weight_upwind) * s.phi_downwind;
  }
};

class LinearUpwind final : public ConvectionScheme {
 public:
  double face_value(const FaceStencil& s) const override {
    return s.phi_upwind + dot(s.grad_upwind, s.to_face);
  }
  bool needs_gradient() const override { return true; }
};

// linear_upwind with the face value clipped to the range of the two cells it lies between: no
// new extremum at a face, so a convected temperature stays within its bounds (the unlimited
// scheme undershoots at steep fronts: 264 K from 273 K inflow next to a hot wall).
class BoundedLinearUpwind final : public ConvectionScheme {
 public:
  double face_value(const FaceStencil& s) const override {
    const double value = s.phi_upwind + dot(s.grad_upwind, s.to_face);
    return std::clamp(value, std::min(s.phi_upwind, s.phi_downwind),
                      std::max(s.phi_upwind, s.phi_downwind));
  }
  bool needs_gradient() const override { return true; }
};

template <class T>
std::unique_ptr<ConvectionScheme> make() {
  return std::make_unique<T>();
}

struct Entry {
  std::string_view name;
  std::unique_ptr<ConvectionScheme> (*make)();
};
const std::array<Entry, 4> kSchemes{{
    {"upwind", make<Upwind>},
    {"central", make<Central>},
    {"linear_upwind", make<LinearUpwind>},
    {"bounded_linear_upwind", make<BoundedLinearUpwind>},
}};

}  // namespace

std::vector<std::string> convection_scheme_names() {
  std::vector<std::string> names;
  for (const auto& e : kSchemes) names.emplace_back(e.name);
  return names;
}

std::unique_ptr<ConvectionScheme> make_convection_scheme(std::string_view name) {
  for (const auto& e : kSchemes) {
    if (e.name == name) return e.make();
  }
  throw InputError(fmt::format("cfd: unknown convection scheme '{}'; valid: {}", name,
                               fmt::join(convection_scheme_names(), ", ")));
}

}  // namespace ember::cfd
