#include "cfd/gradient.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace ember::cfd {
namespace {

using Mat3 = std::array<double, 9>;

void add_outer(Mat3& a, const Vec3& d, double w) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a[3 * i + j] += w * d[i] * d[j];
  }
}

double determinant(const Mat3& a) {
  return a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
         a[2] * (a[3] * a[7] - a[4] * a[6]);
}

Mat3 inverse(const Mat3& a, double det) {
  Mat3 r{};
  r[0] = (a[4] * a[8] - a[5] * a[7]) / det;
  r[1] = (a[2] * a[7] - a[1] * a[8]) / det;
  r[2] = (a[1] * a[5] - a[2] * a[4]) / det;
  r[3] = (a[5] * a[6] - a[3] * a[8]) / det;
  r[4] = (a[0] * a[8] - a[2] * a[6]) / det;
  r[5] = (a[2] * a[3] - a[0] * a[5]) / det;
  r[6] = (a[3] * a[7] - a[4] * a[6]) / det;
  r[7] = (a[1] * a[6] - a[0] * a[7]) / det;
  r[8] = (a[0] * a[4] - a[1] * a[3]) / det;
  return r;
}

}  // namespace

LeastSquaresGradient::LeastSquaresGradient(const mesh::Mesh& m, std::vector<char> use)
    : mesh_(&m), use_(std::move(use)), inverse_(m.n_cells()) {
  const int ni = m.n_internal_faces();
  if (static_cast<int>(use_.size()) != m.n_boundary_faces()) {
    throw Error("cfd: least-squares gradient mask has the wrong size");
  }
  for (int c = 0; c < m.n_cells(); ++c) {
    for (int pass = 0; pass < 2; ++pass) {
      Mat3 a{};
      double scale = 0.0;
      for (int f : m.faces_of_cell(c)) {
        if (f >= ni && !use_[f - ni]) continue;
        const Vec3& d = m.face_deltas[f];
        const double w = 1.0 / dot(d, d);
        add_outer(a, d, w);
        scale += 1.0;
      }
      // In 2D the z row is empty: a unit entry makes the matrix invertible and dphi/dz zero.
      if (m.dimension == 2) a[8] = 1.0;
      const double det = determinant(a);
      // Too few independent directions (a corner cell with its faces left out): take the
      // boundary faces of this cell after all, as points with their current values.
      if (std::abs(det) < 1e-6 * scale * scale || scale < m.dimension) {
        if (pass == 0) {
          for (int f : m.faces_of_cell(c)) {
            if (f >= ni) use_[f - ni] = 1;
          }
          continue;
        }
        throw Error("cfd: cell " + std::to_string(c) + " of " + m.source +
                    " has too few neighbours for a least-squares gradient");
      }
      inverse_[c] = inverse(a, det);
      break;
    }
  }
  const int nc = m.n_cells();
  offsets_.assign(nc + 1, 0);
  for (int c = 0; c < nc; ++c) {
    const Mat3& inv = inverse_[c];
    for (int f : m.faces_of_cell(c)) {
      Vec3 d = m.face_deltas[f];
      int other = 0;
      if (f < ni) {
        const bool is_owner = m.owner[f] == c;
        other = is_owner ? m.neighbour[f] : m.owner[f];
        if (!is_owner) d = -d;
      } else {
        if (!use_[f - ni]) continue;
        other = nc + (f - ni);
      }
      const Vec3 w = d * (1.0 / dot(d, d));
      Vec3 coefficient{};
      for (int i = 0; i < 3; ++i) {
        coefficient[i] = inv[3 * i] * w[0] + inv[3 * i + 1] * w[1] + inv[3 * i + 2] * w[2];
      }
      other_.push_back(other);
      coefficient_.push_back(coefficient);
    }
    offsets_[c + 1] = static_cast<int>(other_.size());
  }
}

void LeastSquaresGradient::compute(std::span<const double> phi,
                                   std::span<const double> phi_boundary,
                                   std::span<Vec3> grad) const {
  const int nc = mesh_->n_cells();
  const int* offsets = offsets_.data();
  const int* other = other_.data();
  const Vec3* coefficient = coefficient_.data();
  parallel_for(nc, [&](int c) {
    const double phi_c = phi[c];
    double g0 = 0.0, g1 = 0.0, g2 = 0.0;
    for (int e = offsets[c]; e < offsets[c + 1]; ++e) {
      const int k = other[e];
      const double dphi = (k < nc ? phi[k] : phi_boundary[k - nc]) - phi_c;
      g0 += coefficient[e][0] * dphi;
      g1 += coefficient[e][1] * dphi;
      g2 += coefficient[e][2] * dphi;
    }
    grad[c] = Vec3{{g0, g1, g2}};
  });
}

std::vector<Vec3> LeastSquaresGradient::compute(std::span<const double> phi,
                                                std::span<const double> phi_boundary) const {
  std::vector<Vec3> grad(mesh_->n_cells());
  compute(phi, phi_boundary, grad);
  return grad;
}

}  // namespace ember::cfd
