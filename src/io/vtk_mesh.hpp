// The mesh and cell fields as VTK UnstructuredGrid (.vtu, binary appended), which ParaView opens.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "mesh/mesh.hpp"

namespace ember::io {

struct CellField {
  std::string name;
  const std::vector<double>* values;  // one per cell
};

void write_mesh_vtu(const std::filesystem::path& path, const mesh::Mesh& mesh,
                    const std::vector<CellField>& fields, double time = 0.0);

}  // namespace ember::io
