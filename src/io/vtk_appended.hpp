// VTK XML files with one raw appended block (shared by the particle and the mesh writers):
// each array is described by a <DataArray ... format="appended" offset="..."/> tag and stored
// in the block as a UInt64 byte count followed by its bytes.
#pragma once

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace ember::io::vtk {

static_assert(std::endian::native == std::endian::little,
              "the VTK writers store native bytes and declare them little-endian");

struct AppendedArray {
  std::string xml_attributes;  // everything of the <DataArray> tag except format and offset
  const char* data = nullptr;
  std::uint64_t bytes = 0;
};

template <typename T>
AppendedArray appended(const std::string& vtk_type, const std::string& name, int components,
                       const std::vector<T>& values) {
  // FieldData arrays are not sized by the Piece, so they say how many tuples they hold.
  return {
      fmt::format(R"(type="{}" Name="{}" NumberOfComponents="{}" NumberOfTuples="{}")", vtk_type,
                  name, components, values.size() / static_cast<std::size_t>(components)),
      reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T)};
}

// Collects the tags in file order with their offsets, then writes the block.
class AppendedBlock {
 public:
  template <typename Arrays>
  std::string tags(const Arrays& arrays, const char* indent) {
    std::string xml;
    for (const auto& a : arrays) {
      xml += fmt::format("{}<DataArray {} format=\"appended\" offset=\"{}\"/>\n", indent,
                         a.xml_attributes, offset_);
      offset_ += sizeof(std::uint64_t) + a.bytes;
      order_.push_back(&a);
    }
    return xml;
  }
  // The file's opening: the XML prolog, <VTKFile>, the dataset element and its FieldData.
  template <typename Arrays>
  std::string begin(const char* dataset, const Arrays& field_data) {
    return fmt::format(
               "<?xml version=\"1.0\"?>\n"
               "<VTKFile type=\"{0}\" version=\"1.0\" byte_order=\"LittleEndian\" "
               "header_type=\"UInt64\">\n"
               "  <{0}>\n"
               "    <FieldData>\n",
               dataset) +
           tags(field_data, "      ") + "    </FieldData>\n";
  }
  // Closes the dataset element and writes the appended block.
  void end(std::ostream& out, const char* dataset) const {
    out << "  </" << dataset << ">\n";
    write(out);
  }
  void write(std::ostream& out) const {
    out << "  <AppendedData encoding=\"raw\">\n   _";
    for (const AppendedArray* a : order_) {
      out.write(reinterpret_cast<const char*>(&a->bytes), sizeof(a->bytes));
      out.write(a->data, static_cast<std::streamsize>(a->bytes));
    }
    out << "\n  </AppendedData>\n</VTKFile>\n";
  }

 private:
  std::uint64_t offset_ = 0;  // from the byte after '_'
  std::vector<const AppendedArray*> order_;
};

}  // namespace ember::io::vtk
