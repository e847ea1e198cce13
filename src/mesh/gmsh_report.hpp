// What the process that runs Gmsh (gmsh_reader.cpp, read in a forked child) sends back to ember:
// Gmsh's raw arrays of the model, before ember's own checks, or the message of the InputError it
// met. Kept apart from gmsh_reader.cpp (no Gmsh here) so that the tests can feed the decoder
// truncated and damaged reports.
//
// The encoding is native byte order (both ends are the same program): a magic number and a kind,
// the model or the message, the magic number again. decode_gmsh_report checks every count against
// the bytes that are left: a child that dies mid-write or writes garbage gives
// MalformedGmshReport, never a huge allocation or a read past the end.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ember::mesh {

// Gmsh element type numbers (Gmsh reference manual, "MSH file format", element types).
constexpr int gmsh_line2 = 1;
constexpr int gmsh_triangle3 = 2;
constexpr int gmsh_quadrangle4 = 3;

// One type of elements of one entity (or of all entities of a dimension).
struct GmshElementBlock {
  int type = 0;
  std::string name;  // Gmsh's name of the type, for messages
  int order = 0;
  std::uint64_t count = 0;  // elements
  std::uint64_t nodes_per_element = 0;
  std::vector<std::size_t> nodes;  // node tags, count x nodes_per_element
};

struct GmshPhysicalCurve {
  int tag = 0;
  std::string name;
  std::vector<GmshElementBlock> blocks;  // the elements of its entities, entity by entity
};

struct GmshModel {
  std::vector<std::size_t> node_tags;
  std::vector<double> coords;  // x, y, z per node
  bool has_3d_elements = false;
  std::vector<GmshElementBlock> surface_blocks;  // all 2D elements
  std::vector<GmshPhysicalCurve> curves;         // in the order of their tags
};

// The decoded report: the model, or the message of the child's InputError.
struct GmshReport {
  GmshModel model;
  std::string error;  // empty: the model
};

// A report that does not decode; what() says where it goes wrong.
class MalformedGmshReport : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[nodiscard]] std::string encode_gmsh_model(const GmshModel& model);
[[nodiscard]] std::string encode_gmsh_error(std::string_view message);
// Throws MalformedGmshReport on anything but a whole, well-formed report.
[[nodiscard]] GmshReport decode_gmsh_report(std::string_view bytes);

}  // namespace ember::mesh
