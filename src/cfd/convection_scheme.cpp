#include "cfd/convection_scheme.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstddef>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "mesh/mesh.hpp"

namespace ember::cfd {
namespace {

// The face loop of the deferred correction for the scheme `Scheme` (the class deriving from
// it), its face_value called directly: a call per face through the virtual table cost the
// momentum's assembly some 30% (docs/results.md, "Cost", session 22).
template <class Scheme>
class SchemeFaceLoop : public ConvectionScheme {
 public:
  void deferred_corrections(const mesh::Mesh& m, std::span<const double> mass_flux,
                            std::span<const ConvectedField> fields) const final {
    const Scheme& scheme = static_cast<const Scheme&>(*this);
    const int ni = m.n_internal_faces();
    const std::size_t n = fields.size();
    parallel_for(ni, [&](int f) {
      const double flux = mass_flux[f];
      const bool from_owner = flux >= 0.0;
      const int u = from_owner ? m.owner[f] : m.neighbour[f];
      const int d = from_owner ? m.neighbour[f] : m.owner[f];
      const double weight_upwind = from_owner ? m.face_weights[f] : 1.0 - m.face_weights[f];
      const Vec3 to_face = m.face_centres[f] - m.cell_centres[u];
      for (std::size_t i = 0; i < n; ++i) {
        const ConvectedField& field = fields[i];
        FaceStencil s;
        s.phi_upwind = field.phi[u];
        s.phi_downwind = field.phi[d];
        s.weight_upwind = weight_upwind;
        if (!field.grad.empty()) s.grad_upwind = field.grad[u];
        s.to_face = to_face;
        field.source[f] = -(flux * (scheme.Scheme::face_value(s) - s.phi_upwind));
      }
    });
  }
};

class Upwind final : public SchemeFaceLoop<Upwind> {
 public:
  double face_value(const FaceStencil& s) const override { return s.phi_upwind; }
  bool is_upwind() const override { return true; }
};

class Central final : public SchemeFaceLoop<Central> {
 public:
  double face_value(const FaceStencil& s) const override {
    return s.weight_upwind * s.phi_upwind + (1.0 - s.weight_upwind) * s.phi_downwind;
  }
};

class LinearUpwind final : public SchemeFaceLoop<LinearUpwind> {
 public:
  double face_value(const FaceStencil& s) const override {
    return s.phi_upwind + dot(s.grad_upwind, s.to_face);
  }
  bool needs_gradient() const override { return true; }
};

// linear_upwind with the face value clipped to the range of the two cells it lies between: no
// new extremum at a face, so a convected temperature stays within its bounds (the unlimited
// scheme undershoots at steep fronts: 264 K from 273 K inflow next to a hot wall).
class BoundedLinearUpwind final : public SchemeFaceLoop<BoundedLinearUpwind> {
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
  names.reserve(kSchemes.size());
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
