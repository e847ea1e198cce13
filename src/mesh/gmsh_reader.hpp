// Reading meshes through the Gmsh C++ API: a .geo script (meshed in 2D on load, with numeric
// parameters passed to its DefineConstant[] block) or a .msh file.
//
// Cells are all 2D elements (3-node triangles, 4-node quadrangles); patches are the physical
// groups of dimension 1 (physical curves), in the order of their tags, named by their names.
// Usage and the full list of errors: docs/mesh.md.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "mesh/mesh.hpp"

namespace ember::mesh {

struct LoadOptions {
  bool verbose = false;  // let Gmsh print its progress to the terminal
};

// Loads `file` (.geo or .msh). `parameters` override the .geo's
// DefineConstant[ name = {default, Name "Parameters/name"} ]; an undeclared name is an error
// listing the declared ones. Throws InputError naming the file on any problem, also when Gmsh
// itself crashes on a damaged file: Gmsh runs in a forked child process (its own session, opened
// and closed there), which sends the model's arrays back through a pipe; the calling process
// never runs Gmsh. Callable many times in one process, from any thread.
[[nodiscard]] Mesh load_mesh(const std::filesystem::path& file,
                             const std::map<std::string, double>& parameters = {},
                             const LoadOptions& options = {});

}  // namespace ember::mesh
