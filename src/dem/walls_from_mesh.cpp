#include "dem/walls_from_mesh.hpp"

#include <string>

namespace ember::dem {

WallSet walls_from_mesh(const mesh::Mesh& mesh, const std::vector<WallProperties>& walls) {
  std::vector<std::string> names;
  for (const auto& w : walls) {
    (void)mesh.patch(w.name);  // throws with the available names
    names.push_back(w.name);
  }
  const mesh::WallSegments ws = mesh.wall_segments(names);
  WallSet set;
  set.vertices = ws.vertices;
  for (const auto& w : walls) {
    const int patch = mesh.find_patch(w.name);
    std::vector<std::array<std::uint32_t, 2>> segs;
    for (std::size_t s = 0; s < ws.segments.size(); ++s) {
      if (ws.segment_patches[s] != patch) continue;
      segs.push_back({static_cast<std::uint32_t>(ws.segments[s][0]),
                      static_cast<std::uint32_t>(ws.segments[s][1])});
    }
    set.add_wall(w, segs);
  }
  set.finalize();
  return set;
}

std::vector<std::array<Vec2, 2>> domain_outline(const mesh::Mesh& mesh) {
  std::vector<std::array<Vec2, 2>> outline;
  for (const auto& patch : mesh.patches) {
    const auto segs = mesh.patch_segments(patch.name);
    outline.insert(outline.end(), segs.begin(), segs.end());
  }
  return outline;
}

}  // namespace ember::dem
