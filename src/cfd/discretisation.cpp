#include "cfd/discretisation.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "core/parallel.hpp"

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

// Per-face contributions of one assembly, gathered into the cells afterwards (gather_fields):
// the owner's and the neighbour's diagonal parts and the source, which goes to the owner with
// its sign and to the neighbour with the opposite one. Kept per thread and field, reused
// between calls.
struct FaceParts {
  std::vector<double> diag_owner, diag_neighbour, source;
  void resize(const mesh::Mesh& m) {
    diag_owner.resize(m.n_faces());
    diag_neighbour.resize(m.n_faces());
    source.resize(m.n_faces());
  }
};

std::array<FaceParts, kMaxFieldsPerTerm>& face_parts(const mesh::Mesh& m, std::size_t fields) {
  if (fields == 0 || fields > kMaxFieldsPerTerm) {
    throw std::invalid_argument("cfd: a term takes 1 to 3 fields");
  }
  thread_local std::array<FaceParts, kMaxFieldsPerTerm> parts;
  for (std::size_t i = 0; i < fields; ++i) parts[i].resize(m);
  return parts;
}

// Each field's parts into its system, all fields in one pass over the cells' faces, each cell's
// faces in their order (face_gather.hpp's way: the owner's part or the neighbour's by index).
template <std::size_t N>
void gather_fields(const mesh::Mesh& m, const std::array<FaceParts, kMaxFieldsPerTerm>& parts,
                   std::span<const FieldTerm> fields) {
  const int nc = m.n_cells();
  const int* offsets = m.cell_face_offsets.data();
  const int* faces = m.cell_faces.data();
  const int* owner = m.owner.data();
  parallel_for(nc, [&](int c) {
    std::array<double, N> diag{}, source{};
    for (int k = offsets[c]; k < offsets[c + 1]; ++k) {
      const int f = faces[k];
      const int side = owner[f] != c;
      for (std::size_t i = 0; i < N; ++i) {
        const double part[2] = {parts[i].diag_owner[f], parts[i].diag_neighbour[f]};
        const double q = parts[i].source[f];
        const double sign[2] = {q, -q};
        diag[i] += part[side];
        source[i] += sign[side];
      }
    }
    for (std::size_t i = 0; i < N; ++i) {
      fields[i].sys->diag[c] += diag[i];
      fields[i].sys->source[c] += source[i];
    }
  });
}

void gather(const mesh::Mesh& m, const std::array<FaceParts, kMaxFieldsPerTerm>& parts,
            std::span<const FieldTerm> fields) {
  switch (fields.size()) {
    case 1:
      gather_fields<1>(m, parts, fields);
      break;
    case 2:
      gather_fields<2>(m, parts, fields);
      break;
    default:
      gather_fields<3>(m, parts, fields);
      break;
  }
}

}  // namespace

void add_diffusion(const mesh::Mesh& m, std::span<const double> gamma,
                   const BoundaryCoefficients& bc, std::span<const Vec3> grad, LinearSystem& sys) {
  const FieldTerm field{{}, grad, &bc, &sys};
  add_diffusion(m, gamma, std::span<const FieldTerm>(&field, 1));
}

void add_diffusion(const mesh::Mesh& m, std::span<const double> gamma,
                   std::span<const FieldTerm> fields) {
  const int ni = m.n_internal_faces();
  const int nf = m.n_faces();
  const std::size_t n = fields.size();
  std::array<FaceParts, kMaxFieldsPerTerm>& parts = face_parts(m, n);
  parallel_for(ni, [&](int f) {
    const auto [delta, k] = over_relaxed(m, f);
    const double d = gamma[f] * delta;
    for (std::size_t i = 0; i < n; ++i) {
      LinearSystem& sys = *fields[i].sys;
      sys.upper[f] -= d;
      sys.lower[f] -= d;
      parts[i].diag_owner[f] = d;
      parts[i].diag_neighbour[f] = d;
      const std::span<const Vec3> grad = fields[i].grad;
      parts[i].source[f] = !grad.empty() ? gamma[f] * dot(k, face_gradient(m, grad, f)) : 0.0;
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    const BoundaryCoefficients& bc = *fields[i].bc;
    const std::span<const Vec3> grad = fields[i].grad;
    for (int f = ni; f < nf; ++f) {  // a few hundred faces: serial
      const int b = f - ni;
      const double ga = gamma[f] * m.face_areas[f];
      parts[i].diag_owner[f] = -ga * bc.gradient_internal[b];
      double source = ga * bc.gradient_boundary[b];
      if (!grad.empty()) {
        source += ga * bc.gradient_internal[b] * dot(grad[m.owner[f]], boundary_skew(m, f));
      }
      parts[i].source[f] = source;
    }
  }
  gather(m, parts, fields);
}

void diffusive_flux(const mesh::Mesh& m, std::span<const double> gamma,
                    const BoundaryCoefficients& bc, std::span<const double> phi,
                    std::span<const Vec3> grad, std::span<double> flux) {
  const int ni = m.n_internal_faces();
  const int nf = m.n_faces();
  parallel_for(ni, [&](int f) {
    const auto [delta, k] = over_relaxed(m, f);
    double value = gamma[f] * delta * (phi[m.neighbour[f]] - phi[m.owner[f]]);
    if (!grad.empty()) value += gamma[f] * dot(k, face_gradient(m, grad, f));
    flux[f] = value;
  });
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
  const FieldTerm field{phi, grad, &bc, &sys};
  add_convection(m, mass_flux, scheme, std::span<const FieldTerm>(&field, 1));
}

void add_convection(const mesh::Mesh& m, std::span<const double> mass_flux,
                    const ConvectionScheme& scheme, std::span<const FieldTerm> fields) {
  const int ni = m.n_internal_faces();
  const int nf = m.n_faces();
  const bool correct = !scheme.is_upwind();
  const std::size_t n = fields.size();
  std::array<FaceParts, kMaxFieldsPerTerm>& parts = face_parts(m, n);
  parallel_for(ni, [&](int f) {
    const double flux = mass_flux[f];
    // Upwind (Patankar Eq. 5.37): a_N = max(-F, 0) for the owner, max(F, 0) for the neighbour.
    for (std::size_t i = 0; i < n; ++i) {
      LinearSystem& sys = *fields[i].sys;
      parts[i].diag_owner[f] = std::max(flux, 0.0);
      sys.upper[f] += std::min(flux, 0.0);
      parts[i].diag_neighbour[f] = std::max(-flux, 0.0);
      sys.lower[f] -= std::max(flux, 0.0);
      parts[i].source[f] = -0.0;  // upwind's correction; the scheme's below
    }
  });
  if (correct) {
    std::array<ConvectedField, kMaxFieldsPerTerm> convected;
    for (std::size_t i = 0; i < n; ++i) {
      convected[i] = {fields[i].phi, fields[i].grad, parts[i].source};
    }
    scheme.deferred_corrections(m, mass_flux, std::span<const ConvectedField>(convected.data(), n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const BoundaryCoefficients& bc = *fields[i].bc;
    for (int f = ni; f < nf; ++f) {  // a few hundred faces: serial
      const int b = f - ni;
      const double flux = mass_flux[f];
      parts[i].diag_owner[f] = flux * bc.value_internal[b];
      parts[i].source[f] = -flux * bc.value_boundary[b];
    }
  }
  gather(m, parts, fields);
}

void add_euler_ddt(const mesh::Mesh& m, std::span<const double> rho_alpha,
                   std::span<const double> rho_alpha_old, std::span<const double> phi_old,
                   double dt, LinearSystem& sys) {
  const int nc = m.n_cells();
  parallel_for(nc, [&](int c) {
    const double v = m.cell_volumes[c] / dt;
    sys.diag[c] += rho_alpha[c] * v;
    sys.source[c] += rho_alpha_old[c] * v * phi_old[c];
  });
}

void add_source(const mesh::Mesh& m, std::span<const double> explicit_part,
                std::span<const double> implicit_coefficient, LinearSystem& sys) {
  const int nc = m.n_cells();
  parallel_for(nc, [&](int c) {
    if (!explicit_part.empty()) sys.source[c] += m.cell_volumes[c] * explicit_part[c];
    if (!implicit_coefficient.empty()) sys.diag[c] += m.cell_volumes[c] * implicit_coefficient[c];
  });
}

void relax(double lambda, std::span<const double> phi_previous, LinearSystem& sys) {
  if (lambda >= 1.0) return;
  const auto nc = static_cast<std::ptrdiff_t>(sys.diag.size());
  parallel_for(nc, [&](std::ptrdiff_t c) {
    const double a = sys.diag[c] / lambda;
    sys.source[c] += (a - sys.diag[c]) * phi_previous[c];
    sys.diag[c] = a;
  });
}

}  // namespace ember::cfd
