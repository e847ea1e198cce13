// Convection schemes: the face value phi_f of a convected quantity, from the upwind cell U and
// the downwind cell D. The matrix always takes the upwind value (diagonally dominant, Patankar
// Sec. 5.2); a higher-order scheme enters by deferred correction, an explicit source
// F (phi_f^scheme - phi_f^upwind) lagged by one iteration (Khosla & Rubin 1974; Ferziger & Peric
// Sec. 5.4.2), so it is exact at convergence and the matrix stays an M-matrix.
// Registry (convection_scheme.cpp):
//   upwind         phi_f = phi_U                                  (first order)
//   central        phi_f = w phi_U + (1 - w) phi_D                (second order; unbounded)
//   linear_upwind  phi_f = phi_U + grad phi_U . (x_f - x_U)       (second order; the
//                  gradient-reconstructed upwind-biased scheme for unstructured cells, Moukalled
//                  et al. Sec. 11.4 "second order upwind"; OpenFOAM's linearUpwind)
//   bounded_linear_upwind  linear_upwind with phi_f clipped to [min, max] of phi_U and phi_D
//                  (no new extrema at faces; first order where it clips)
// Usage: `convection: linear_upwind`.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/vec.hpp"

namespace ember::mesh {
struct Mesh;
}

namespace ember::cfd {

struct FaceStencil {
  double phi_upwind = 0.0;
  double phi_downwind = 0.0;
  double weight_upwind = 1.0;  // linear interpolation weight of the upwind cell
  Vec3 grad_upwind{};
  Vec3 to_face{};  // x_f - x_U
};

// One field of a deferred correction: its values and gradient in, its per-face source out.
struct ConvectedField {
  std::span<const double> phi;
  std::span<const Vec3> grad;  // empty when the scheme needs none
  std::span<double> source;    // per face; the internal faces' entries are written
};

class ConvectionScheme {
 public:
  virtual ~ConvectionScheme() = default;
  [[nodiscard]] virtual double face_value(const FaceStencil& s) const = 0;
  // For every internal face f and every field, source[f] = -F_f (phi_f - phi_U): the deferred
  // correction (Ferziger & Peric Eq. 5.62) with phi_f = face_value(), which the loop inlines
  // (one loop per scheme, SchemeFaceLoop in convection_scheme.cpp).
  virtual void deferred_corrections(const mesh::Mesh& m, std::span<const double> mass_flux,
                                    std::span<const ConvectedField> fields) const = 0;
  // Upwind needs no correction pass.
  [[nodiscard]] virtual bool is_upwind() const { return false; }
  [[nodiscard]] virtual bool needs_gradient() const { return false; }
};

[[nodiscard]] std::unique_ptr<ConvectionScheme> make_convection_scheme(std::string_view name);
[[nodiscard]] std::vector<std::string> convection_scheme_names();

}  // namespace ember::cfd
