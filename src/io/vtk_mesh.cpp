#include "io/vtk_mesh.hpp"

#include <fmt/format.h>

#include <cstdint>

#include "core/atomic_file.hpp"
#include "io/vtk_appended.hpp"

namespace ember::io {

void write_mesh_vtu(const std::filesystem::path& path, const mesh::Mesh& mesh,
                    const std::vector<CellField>& fields, double time) {
  std::vector<double> points(3 * mesh.points.size());
  for (std::size_t i = 0; i < mesh.points.size(); ++i) {
    for (int k = 0; k < 3; ++k) points[3 * i + static_cast<std::size_t>(k)] = mesh.points[i][k];
  }
  std::vector<std::int64_t> connectivity, offsets;
  std::vector<std::uint8_t> types;
  for (int c = 0; c < mesh.n_cells(); ++c) {
    const auto nodes = mesh.nodes_of_cell(c);
    for (int v : nodes) connectivity.push_back(v);
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
    // VTK_TRIANGLE 5, VTK_QUAD 9, VTK_POLYGON 7.
    types.push_back(nodes.size() == 3 ? 5 : nodes.size() == 4 ? 9 : 7);
  }
  const std::vector<double> time_value{time};
  const vtk::AppendedArray field_data[] = {vtk::appended("Float64", "TimeValue", 1, time_value)};
  std::vector<vtk::AppendedArray> cell_data;
  for (const auto& f : fields) cell_data.push_back(vtk::appended("Float64", f.name, 1, *f.values));
  const vtk::AppendedArray point_array[] = {vtk::appended("Float64", "Points", 3, points)};
  const vtk::AppendedArray cells[] = {vtk::appended("Int64", "connectivity", 1, connectivity),
                                      vtk::appended("Int64", "offsets", 1, offsets),
                                      vtk::appended("UInt8", "types", 1, types)};
  write_file_atomically(path, [&](std::ostream& out) {
    vtk::AppendedBlock block;
    out << block.begin("UnstructuredGrid", field_data)
        << fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
                       mesh.points.size(), mesh.n_cells())
        << "      <CellData>\n"
        << block.tags(cell_data, "        ")
        << "      </CellData>\n"
           "      <Points>\n"
        << block.tags(point_array, "        ")
        << "      </Points>\n"
           "      <Cells>\n"
        << block.tags(cells, "        ")
        << "      </Cells>\n"
           "    </Piece>\n";
    block.end(out, "UnstructuredGrid");
  });
}

}  // namespace ember::io
