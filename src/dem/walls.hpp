// DEM walls: line segments (the boundary faces of named mesh patches) and their end points.
// A particle touches a segment's interior, or one of its end points (a vertex) when the vertex
// is its closest point on every segment that meets there. A tube drawn as a polygon of many
// edges then acts as a smooth cylinder (no double contact at a vertex, no snag), and a flat wall
// split into many edges acts as one plane.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/vec.hpp"

namespace ember::dem {

struct WallProperties {
  std::string name;                  // the mesh patch (Gmsh physical group)
  bool adiabatic = true;             // no conduction into particles when true
  double temperature = 0;            // [K] when !adiabatic
  Vec2 oscillation_amplitude{};      // displacement = A sin(2 pi f t) [m]
  double oscillation_frequency = 0;  // [Hz]

  [[nodiscard]] Vec2 displacement(double t) const;
  [[nodiscard]] Vec2 velocity(double t) const;
};

struct WallSet {
  std::vector<WallProperties> walls;
  std::vector<Vec2> vertices;                          // rest positions
  std::vector<std::array<std::uint32_t, 2>> segments;  // vertex indices
  std::vector<std::uint32_t> segment_wall;             // wall of each segment
  // Incident segments of each vertex (CSR).
  std::vector<std::uint32_t> vertex_segment_offsets, vertex_segments;
  std::vector<std::uint32_t> vertex_wall;  // wall of a vertex: that of its first segment

  // Features: segments are 0..S-1, vertices S..S+V-1.
  [[nodiscard]] std::size_t feature_count() const { return segments.size() + vertices.size(); }
  [[nodiscard]] std::uint32_t feature_wall(std::uint32_t f) const {
    return f < segments.size() ? segment_wall[f] : vertex_wall[f - segments.size()];
  }

  // Adds a wall made of segments between `vertices` (set them first: walls that meet share
  // their vertex). Returns the wall's index. Call finalize() after the last wall.
  std::uint32_t add_wall(const WallProperties& properties,
                         const std::vector<std::array<std::uint32_t, 2>>& wall_segments);
  // Builds the vertex-to-segment lists; vertices on no segment are dropped.
  void finalize();

  // Closest point of feature f to p, with f's wall displaced by `shift`; returns false when the
  // feature is not the particle's contact feature (projection outside a segment's interior, or
  // a vertex that is not the closest point of all its segments).
  [[nodiscard]] bool closest_point(std::uint32_t f, const Vec2& p, const Vec2& shift,
                                   Vec2& closest) const;

  // Lower-left and upper-right corners of the walls at rest.
  void bounds(Vec2& lo, Vec2& hi) const;
};

// Distance from p to the segment a-b (end points included; a == b is a point).
double distance_to_segment(const Vec2& a, const Vec2& b, const Vec2& p);

// True if p lies inside the region bounded by the closed polygon(s) of `segments` (even-odd
// rule, so a tube inside a bed is a hole).
bool inside_segments(const Vec2& p, const std::vector<std::array<Vec2, 2>>& segments);

}  // namespace ember::dem
