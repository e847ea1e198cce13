// The mesh as a .vtu: the header names what ParaView needs, and the appended block holds the
// arrays in the order and sizes the header gives.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "io/vtk_mesh.hpp"
#include "mesh/mesh_builder.hpp"

namespace ember::io {
namespace {

TEST(VtkMesh, WritesCellsPointsAndCellFields) {
  const mesh::Mesh m = mesh::make_rectangle_mesh(3, 2, 3.0, 2.0);
  std::vector<double> field(static_cast<std::size_t>(m.n_cells()));
  for (std::size_t c = 0; c < field.size(); ++c) field[c] = 10.0 + static_cast<double>(c);
  const auto path = std::filesystem::temp_directory_path() / "ember_vtk_mesh_test.vtu";
  write_mesh_vtu(path, m, {{"pressure", &field}}, 0.5);
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("type=\"UnstructuredGrid\""), std::string::npos);
  EXPECT_NE(text.find("NumberOfPoints=\"12\" NumberOfCells=\"6\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"pressure\""), std::string::npos);
  // Arrays in the block: TimeValue first, then the cell field (as the header lists them).
  const auto start = text.find('_', text.find("<AppendedData")) + 1;
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, text.data() + start, sizeof bytes);
  ASSERT_EQ(bytes, sizeof(double));
  double time = 0;
  std::memcpy(&time, text.data() + start + 8, sizeof time);
  EXPECT_EQ(time, 0.5);
  const std::size_t next = start + 16;
  std::memcpy(&bytes, text.data() + next, sizeof bytes);
  ASSERT_EQ(bytes, 6 * sizeof(double));
  double first = 0, last = 0;
  std::memcpy(&first, text.data() + next + 8, sizeof first);
  std::memcpy(&last, text.data() + next + 8 + 5 * 8, sizeof last);
  EXPECT_EQ(first, 10.0);
  EXPECT_EQ(last, 15.0);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace ember::io
