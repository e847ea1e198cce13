// DEM walls from the mesh's boundary: the faces of the named patches become wall segments, and
// patches that meet share their vertex (a bed corner is one vertex of two walls).
#pragma once

#include <array>
#include <vector>

#include "dem/walls.hpp"
#include "mesh/mesh.hpp"

namespace ember::dem {

// One wall per entry of `walls`, named after its patch. Throws ember::InputError naming the
// available patches when a name is not a patch of the mesh.
WallSet walls_from_mesh(const mesh::Mesh& mesh, const std::vector<WallProperties>& walls);

// Every boundary face of the mesh as a segment: the closed outline of the domain (with holes),
// for "is this point inside the domain" tests.
std::vector<std::array<Vec2, 2>> domain_outline(const mesh::Mesh& mesh);

}  // namespace ember::dem
