// Small fixed-size vectors for the particle kernels and the mesh geometry.
// Dimension is a template parameter so that the 2D kernels can grow a 3D twin without rewrite.
#pragma once

#include <array>
#include <cmath>
#include <type_traits>

namespace ember {

template <int Dim>
struct Vec {
  std::array<double, Dim> c{};

  constexpr double& operator[](int k) { return c[k]; }
  constexpr double operator[](int k) const { return c[k]; }

  constexpr Vec& operator+=(const Vec& o) {
    for (int k = 0; k < Dim; ++k) c[k] += o.c[k];
    return *this;
  }
  constexpr Vec& operator-=(const Vec& o) {
    for (int k = 0; k < Dim; ++k) c[k] -= o.c[k];
    return *this;
  }
  constexpr Vec& operator*=(double s) {
    for (int k = 0; k < Dim; ++k) c[k] *= s;
    return *this;
  }
  friend constexpr Vec operator+(Vec a, const Vec& b) { return a += b; }
  friend constexpr Vec operator-(Vec a, const Vec& b) { return a -= b; }
  friend constexpr Vec operator*(Vec a, double s) { return a *= s; }
  friend constexpr Vec operator*(double s, Vec a) { return a *= s; }
  friend constexpr Vec operator-(Vec a) { return a *= -1.0; }
};

using Vec2 = Vec<2>;
using Vec3 = Vec<3>;

template <int Dim>
constexpr double dot(const Vec<Dim>& a, const Vec<Dim>& b) {
  double s = 0.0;
  for (int k = 0; k < Dim; ++k) s += a[k] * b[k];
  return s;
}

template <int Dim>
inline double norm(const Vec<Dim>& a) {
  return std::sqrt(dot(a, a));
}

// Rotation quantity (angular velocity, torque) of a Dim-dimensional body: a scalar about the
// out-of-plane axis in 2D, a vector in 3D.
template <int Dim>
using Rot = std::conditional_t<Dim == 2, double, Vec3>;

// 2D cross product a x b (its z component).
constexpr double cross(const Vec2& a, const Vec2& b) { return a[0] * b[1] - a[1] * b[0]; }
// omega (about z) x r.
constexpr Vec2 cross(double omega, const Vec2& r) { return Vec2{{-omega * r[1], omega * r[0]}}; }

}  // namespace ember
