#include "dem/walls.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace ember::dem {

Vec2 WallProperties::displacement(double t) const {
  if (oscillation_frequency <= 0) return {};
  return std::sin(2.0 * std::numbers::pi * oscillation_frequency * t) * oscillation_amplitude;
}

Vec2 WallProperties::velocity(double t) const {
  if (oscillation_frequency <= 0) return {};
  const double w = 2.0 * std::numbers::pi * oscillation_frequency;
  return (w * std::cos(w * t)) * oscillation_amplitude;
}

std::uint32_t WallSet::add_wall(const WallProperties& properties,
                                const std::vector<std::array<std::uint32_t, 2>>& wall_segments) {
  const auto w = static_cast<std::uint32_t>(walls.size());
  walls.push_back(properties);
  for (const auto& s : wall_segments) {
    if (s[0] >= vertices.size() || s[1] >= vertices.size() || s[0] == s[1]) {
      throw Error(fmt::format("wall '{}': segment ({}, {}) does not join two distinct vertices",
                              properties.name, s[0], s[1]));
    }
    segments.push_back(s);
    segment_wall.push_back(w);
  }
  return w;
}

void WallSet::finalize() {
  // Drop vertices that no segment uses (mesh points inside the domain, or on non-wall patches).
  std::vector<std::uint32_t> remap(vertices.size(), UINT32_MAX);
  std::vector<Vec2> used;
  for (auto& s : segments) {
    for (auto& v : s) {
      if (remap[v] == UINT32_MAX) {
        remap[v] = static_cast<std::uint32_t>(used.size());
        used.push_back(vertices[v]);
      }
      v = remap[v];
    }
  }
  vertices = std::move(used);

  const std::size_t nv = vertices.size();
  vertex_segment_offsets.assign(nv + 1, 0);
  for (const auto& s : segments) {
    ++vertex_segment_offsets[s[0] + 1];
    ++vertex_segment_offsets[s[1] + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) vertex_segment_offsets[v + 1] += vertex_segment_offsets[v];
  vertex_segments.assign(vertex_segment_offsets[nv], 0);
  std::vector<std::uint32_t> fill(vertex_segment_offsets.begin(), vertex_segment_offsets.end() - 1);
  for (std::uint32_t s = 0; s < segments.size(); ++s) {
    vertex_segments[fill[segments[s][0]]++] = s;
    vertex_segments[fill[segments[s][1]]++] = s;
  }
  vertex_wall.assign(nv, 0);
  for (std::size_t v = 0; v < nv; ++v) {
    vertex_wall[v] = segment_wall[vertex_segments[vertex_segment_offsets[v]]];
  }
}

namespace {

// Projection parameter of p on segment a-b: 0 at a, 1 at b.
double projection(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  return dot(p - a, ab) / dot(ab, ab);
}

}  // namespace

bool WallSet::closest_point(std::uint32_t f, const Vec2& p, const Vec2& shift,
                            Vec2& closest) const {
  const std::size_t ns = segments.size();
  if (f < ns) {
    const Vec2 a = vertices[segments[f][0]] + shift;
    const Vec2 b = vertices[segments[f][1]] + shift;
    const double t = projection(a, b, p);
    // Open interval: at t = 0 or 1 exactly the vertex is the contact feature.
    if (!(t > 0.0 && t < 1.0)) return false;
    closest = a + t * (b - a);
    return true;
  }
  const std::uint32_t v = f - static_cast<std::uint32_t>(ns);
  const Vec2 c = vertices[v] + shift;
  for (std::uint32_t k = vertex_segment_offsets[v]; k < vertex_segment_offsets[v + 1]; ++k) {
    const auto& s = segments[vertex_segments[k]];
    const Vec2 a = vertices[s[0]] + shift;
    const Vec2 b = vertices[s[1]] + shift;
    const double t = projection(a, b, p);
    // The vertex counts only where p projects beyond this segment's end at the vertex.
    if (s[0] == v ? t > 0.0 : t < 1.0) return false;
  }
  closest = c;
  return true;
}

void WallSet::bounds(Vec2& lo, Vec2& hi) const {
  lo = {{INFINITY, INFINITY}};
  hi = {{-INFINITY, -INFINITY}};
  for (const auto& v : vertices) {
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::min(lo[k], v[k]);
      hi[k] = std::max(hi[k], v[k]);
    }
  }
}

double distance_to_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  const double l2 = dot(ab, ab);
  if (l2 == 0) return norm(p - a);
  const double t = std::clamp(dot(p - a, ab) / l2, 0.0, 1.0);
  return norm(p - (a + t * ab));
}

bool inside_segments(const Vec2& p, const std::vector<std::array<Vec2, 2>>& segments) {
  bool inside = false;
  for (const auto& s : segments) {
    const Vec2& a = s[0];
    const Vec2& b = s[1];
    if ((a[1] > p[1]) != (b[1] > p[1])) {
      const double x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
      if (x > p[0]) inside = !inside;
    }
  }
  return inside;
}

}  // namespace ember::dem
