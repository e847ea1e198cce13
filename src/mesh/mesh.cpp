#include "mesh/mesh.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace ember::mesh {

namespace {

Vec2 in_plane(const Vec3& p) { return Vec2{{p[0], p[1]}}; }

}  // namespace

int Mesh::find_patch(std::string_view name) const {
  for (std::size_t i = 0; i < patches.size(); ++i) {
    if (patches[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

const Patch& Mesh::patch(std::string_view name) const {
  const int i = find_patch(name);
  if (i < 0) {
    throw InputError(fmt::format("{}: no boundary patch named '{}'; the mesh has: {}",
                                 source.empty() ? "mesh" : source, name,
                                 fmt::join(patch_names(), ", ")));
  }
  return patches[static_cast<std::size_t>(i)];
}

int Mesh::patch_of_face(int face) const {
  if (face < n_internal_faces()) return -1;
  for (std::size_t i = 0; i < patches.size(); ++i) {
    if (face >= patches[i].start && face < patches[i].end()) return static_cast<int>(i);
  }
  return -1;
}

std::vector<std::string> Mesh::patch_names() const {
  std::vector<std::string> names;
  names.reserve(patches.size());
  for (const Patch& p : patches) names.push_back(p.name);
  return names;
}

std::vector<std::array<int, 2>> Mesh::patch_segment_nodes(std::string_view name) const {
  const Patch& p = patch(name);
  std::vector<std::array<int, 2>> segments;
  segments.reserve(static_cast<std::size_t>(p.size));
  for (int f = p.start; f < p.end(); ++f) {
    const auto nodes = nodes_of_face(f);
    segments.push_back({nodes[0], nodes[1]});
  }
  return segments;
}

std::vector<std::array<Vec2, 2>> Mesh::patch_segments(std::string_view name) const {
  std::vector<std::array<Vec2, 2>> segments;
  for (const auto& [a, b] : patch_segment_nodes(name)) {
    segments.push_back({in_plane(points[a]), in_plane(points[b])});
  }
  return segments;
}

WallSegments Mesh::wall_segments(std::span<const std::string> names) const {
  WallSegments walls;
  std::vector<int> vertex_of_point(points.size(), -1);
  auto vertex = [&](int point) {
    int& v = vertex_of_point[static_cast<std::size_t>(point)];
    if (v < 0) {
      v = static_cast<int>(walls.vertices.size());
      walls.vertices.push_back(in_plane(points[point]));
      walls.vertex_points.push_back(point);
    }
    return v;
  };
  for (const std::string& name : names) {
    const int patch_index = find_patch(name);
    const Patch& p = patch(name);  // throws with the list of names when missing
    for (int f = p.start; f < p.end(); ++f) {
      const auto nodes = nodes_of_face(f);
      walls.segments.push_back({vertex(nodes[0]), vertex(nodes[1])});
      walls.segment_faces.push_back(f);
      walls.segment_patches.push_back(patch_index);
    }
  }
  // Vertex-to-segment incidence (CSR by counting sort).
  walls.vertex_segment_offsets.assign(walls.vertices.size() + 1, 0);
  for (const auto& s : walls.segments) {
    for (int v : s) ++walls.vertex_segment_offsets[static_cast<std::size_t>(v) + 1];
  }
  for (std::size_t v = 0; v < walls.vertices.size(); ++v) {
    walls.vertex_segment_offsets[v + 1] += walls.vertex_segment_offsets[v];
  }
  walls.vertex_segments.resize(static_cast<std::size_t>(walls.vertex_segment_offsets.back()));
  std::vector<int> fill(walls.vertex_segment_offsets.begin(),
                        walls.vertex_segment_offsets.end() - 1);
  for (std::size_t s = 0; s < walls.segments.size(); ++s) {
    for (int v : walls.segments[s]) {
      walls.vertex_segments[static_cast<std::size_t>(fill[static_cast<std::size_t>(v)]++)] =
          static_cast<int>(s);
    }
  }
  return walls;
}

std::int64_t mesh_fingerprint(const Mesh& mesh) {
  std::uint64_t h = 14695981039346656037ULL;
  const auto add = [&h](const void* data, std::size_t bytes) {
    const auto* c = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < bytes; ++k) h = (h ^ c[k]) * 1099511628211ULL;
  };
  const auto add_ints = [&add](const std::vector<int>& v) {
    const auto n = static_cast<std::uint64_t>(v.size());
    add(&n, sizeof n);
    add(v.data(), v.size() * sizeof(int));
  };
  for (const Vec3& q : mesh.points) add(q.c.data(), sizeof(double) * 2);
  for (const auto* v : {&mesh.cell_node_offsets, &mesh.cell_nodes, &mesh.face_node_offsets,
                        &mesh.face_nodes, &mesh.owner, &mesh.neighbour}) {
    add_ints(*v);
  }
  return static_cast<std::int64_t>(h);
}

}  // namespace ember::mesh
