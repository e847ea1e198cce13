#include "cfd/discretisation.hpp"

#include <algorithm>
#include <vector>

#include "cfd/face_gather.hpp"

namespace ember::cfd {
namespace {

// The implicit coefficient |S|^2 / (d . S) and the explicit vector k = S - d |S|^2 / (d . S).
struct Decomposition {
  double delta;
  Vec3 k;
};

[[gnu::always_inline]] inline Decomposition over_relaxed(const mesh::Mesh& m, int f) {
  const Vec3& s = m.face_area_vectors[f];
  const Vec3& d = m.face_deltas[f];
  const double s2 = dot(s, s);
  const double ds = dot(d, s);
  return {s2 / ds, s - d * (s2 / ds)};
}

// The part of the owner-to-face vector along the face, t = d - (d . n) n: the normal
// gradient of a boundary face is taken from the point x_f - (d . n) n on the face normal through
// x_f, phi there = phi_P + grad phi_P . t (Moukalled et al. Sec. 8.6.3).
[[gnu::always_inline]] inline Vec3 boundary_skew(const mesh::Mesh& m, int f) {
  const Vec3 n = m.face_area_vectors[f] * (1.0 / m.face_areas[f]);
  const Vec3& d = m.face_deltas[f];
  return d - n * dot(d, n);
}

[[gnu::always_inline]] inline Vec3 face_gradient(const mesh::Mesh& m, std::span<const Vec3> grad,
                                                 int f) {
  const double w = m.face_weights[f];
  return grad[m.owner[f]] * w + grad[m.neighbour[f]] * (1.0 - w);
}

// Per-face contributions of one assembly, gathered into the cells afterwards (face_gather.hpp):
// the owner's and the neighbour's diagonal parts and the source, which goes to the owner with
// its sign and to the neighbour with the opposite one. Kept per thread, reused between calls.
struct FaceParts {
  std::vector<double> diag_owner, diag_neighbour, source;
  void resize(const mesh::Mesh& m) {
    diag_owner.resize(m.n_faces());
    diag_neighbour.resize(m.n_faces());
    source.resize(m.n_faces());
  }
};

FaceParts& face_parts(const mesh::Mesh& m) {
  thread_local FaceParts parts;
  parts.resize(m);
  return parts;
}

void gather(const mesh::Mesh& m, const FaceParts& parts, LinearSystem& sys) {
  detail::gather_sides(m, parts.diag_owner, parts.diag_neighbour, sys.diag);
  detail::gather_antisymmetric(m, parts.source, sys.source);
}

}  // namespace

void add_diffusion(const mesh::Mesh& m, std::span<const double> gamma,
                   const BoundaryCoefficients& bc, std::span<const Vec3> grad, LinearSystem& sys) {
  const int ni = m.n_internal_faces();
  const int nf = m.n_faces();
  FaceParts& parts = face_parts(m);
  const bool correct = !grad.empty();
#pragma omp parallel for schedule(static)
  for (int f = 0; f < ni; ++f) {
    const auto [delta, k] = over_relaxed(m, f);
    const double d = gamma[f] * delta;
    sys.upper[f] -= d;
    sys.lower[f] -= d;
    parts.diag_owner[f] = d;
    parts.diag_neighbour[f] = d;
    parts.source[f] = correct ? gamma[f] * dot(k, face_gradient(m, grad, f)) : 0.0;
  }
  for (int f = ni; f < nf; ++f) {  // a few hundred faces: serial
    const int b = f - ni;
    const double ga = gamma[f] * m.face_areas[f];
    parts.diag_owner[f] = -ga * bc.gradient_internal[b];
    double source = ga * bc.gradient_boundary[b];
    if (correct) {
      source += ga * bc.gradient_internal[b] * dot(grad[m.owner[f]], boundary_skew(m, f));
    }
    parts.source[f] = source;
  }
  gather(m, parts, sys);
}

void diffusive_flux(const mesh::Mesh& m, std::span<const double> gamma,
                    const BoundaryCoefficients& bc, std::span<const double> phi,
                    std::span<const Vec3> grad, std::span<double> flux) {
  const int ni = m.n_internal_faces();
  const int nf = m.n_faces();
#pragma omp parallel for schedule(static)
  for (int f = 0; f < ni; ++f) {
    const auto [delta, k] = over_relaxed(m, f);
    double value = gamma[f] * delta * (phi[m.neighbour[f]] - phi[m.owner[f]]);
    if (!grad.empty()) value += gamma[f] * dot(k, face_gradient(m, grad, f));
    flux[f] = value;
  }
  boundary_diffusive_flux(
      m, gamma, bc, phi, grad,
      flux.subspan(static_cast<std::size_t>(ni), static_cast<std::size_t>(nf - ni)));
}

void boundary_diffusive_flux(const mesh::Mesh& m, std::span<const double> gamma,
                             const BoundaryCoefficients& bc, std::span<const double> phi,
                             std::span<const Vec3> grad, std::span<double> flux) {
  const int ni = m.n_internal_faces();
  for (int f = ni; f < m.n_faces(); ++f) {  // a few hundred faces: serial
    const int b = f - ni;
    const int p = m.owner[f];
    double value = bc.gradient_internal[b] * phi[p] + bc.gradient_boundary[b];
    if (!grad.empty()) value += bc.gradient_internal[b] * dot(grad[p], boundary_skew(m, f));
    flux[b] = gamma[f] * m.face_areas[f] * value;
  }
}

void add_convection(const mesh::Mesh& m, std::span<const double> mass_flux,
                    const BoundaryCoefficients& bc, const ConvectionScheme& scheme,
                    std::span<const double> phi, std::span<const Vec3> grad, LinearSystem& sys) {
  const int ni = m.n_internal_faces();
  const int nf = m.n_faces();
  const bool correct = !scheme.is_upwind();
  FaceParts& parts = face_parts(m);
#pragma omp parallel for schedule(static)
  for (int f = 0; f < ni; ++f) {
    const int p = m.owner[f];
    const int n = m.neighbour[f];
    const double flux = mass_flux[f];
    // Upwind (Patankar Eq. 5.37): a_N = max(-F, 0) for the owner, max(F, 0) for the neighbour.
    parts.diag_owner[f] = std::max(flux, 0.0);
    sys.upper[f] += std::min(flux, 0.0);
    parts.diag_neighbour[f] = std::max(-flux, 0.0);
    sys.lower[f] -= std::max(flux, 0.0);
    double deferred = 0.0;
    if (correct) {
      const bool from_owner = flux >= 0.0;
      const int u = from_owner ? p : n;
      FaceStencil s;
      s.phi_upwind = phi[u];
      s.phi_downwind = phi[from_owner ? n : p];
      s.weight_upwind = from_owner ? m.face_weights[f] : 1.0 - m.face_weights[f];
      if (!grad.empty()) s.grad_upwind = grad[u];
      s.to_face = m.face_centres[f] - m.cell_centres[u];
      deferred = flux * (scheme.face_value(s) - s.phi_upwind);
    }
    parts.source[f] = -deferred;
  }
  for (int f = ni; f < nf; ++f) {  // a few hundred faces: serial
    const int b = f - ni;
    const double flux = mass_flux[f];
    parts.diag_owner[f] = flux * bc.value_internal[b];
    parts.source[f] = -flux * bc.value_boundary[b];
  }
  gather(m, parts, sys);
}

void add_euler_ddt(const mesh::Mesh& m, std::span<const double> rho_alpha,
                   std::span<const double> rho_alpha_old, std::span<const double> phi_old,
                   double dt, LinearSystem& sys) {
  const int nc = m.n_cells();
#pragma omp parallel for schedule(static)
  for (int c = 0; c < nc; ++c) {
    const double v = m.cell_volumes[c] / dt;
    sys.diag[c] += rho_alpha[c] * v;
    sys.source[c] += rho_alpha_old[c] * v * phi_old[c];
  }
}

void add_source(const mesh::Mesh& m, std::span<const double> explicit_part,
                std::span<const double> implicit_coefficient, LinearSystem& sys) {
  const int nc = m.n_cells();
#pragma omp parallel for schedule(static)
  for (int c = 0; c < nc; ++c) {
    if (!explicit_part.empty()) sys.source[c] += m.cell_volumes[c] * explicit_part[c];
    if (!implicit_coefficient.empty()) sys.diag[c] += m.cell_volumes[c] * implicit_coefficient[c];
  }
}

void relax(double lambda, std::span<const double> phi_previous, LinearSystem& sys) {
  if (lambda >= 1.0) return;
  const auto nc = static_cast<std::ptrdiff_t>(sys.diag.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t c = 0; c < nc; ++c) {
    const double a = sys.diag[c] / lambda;
    sys.source[c] += (a - sys.diag[c]) * phi_previous[c];
    sys.diag[c] = a;
  }
}

}  // namespace ember::cfd
