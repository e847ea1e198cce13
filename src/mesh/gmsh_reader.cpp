#include "mesh/gmsh_reader.hpp"

#include <fmt/format.h>
#include <gmsh.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <mutex>
#include <unordered_map>

#include "core/error.hpp"
#include "mesh/mesh_builder.hpp"

namespace ember::mesh {

namespace {

// Gmsh element type numbers (Gmsh reference manual, "MSH file format", element types).
constexpr int gmsh_line2 = 1;
constexpr int gmsh_triangle3 = 2;
constexpr int gmsh_quadrangle4 = 3;

// The onelab prefix of the parameters a .geo declares with DefineConstant[... Name "..."].
constexpr std::string_view parameter_prefix = "Parameters/";

// Gmsh keeps global state (the model, the options, the ONELAB database, the parser): one
// session at a time, opened and closed around each load.
std::mutex gmsh_mutex;

// An open Gmsh session that collects Gmsh's messages. General.AbortOnError = 0: with the API's
// default (throw from inside the .geo parser) a syntax error leaves the parser's input buffer
// behind and every later .geo in the process fails to parse; errors are read from the log.
class GmshSession {
 public:
  GmshSession(std::string file, bool verbose) : file_(std::move(file)) {
    gmsh::initialize(0, nullptr, false);  // no gmshrc: the same mesh on every machine
    gmsh::option::setNumber("General.Terminal", verbose ? 1 : 0);
    gmsh::option::setNumber("General.AbortOnError", 0);
    gmsh::onelab::clear();  // the ONELAB database survives finalize()
    gmsh::logger::start();
  }
  ~GmshSession() {
    gmsh::logger::stop();
    gmsh::onelab::clear();
    gmsh::finalize();
  }
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

  // Gmsh's error messages since the last call.
  std::vector<std::string> take_errors() {
    std::vector<std::string> log;
    gmsh::logger::get(log);
    std::vector<std::string> errors;
    for (std::size_t i = seen_; i < log.size(); ++i) {
      if (log[i].starts_with("Error")) {
        std::string_view m = log[i];
        m.remove_prefix(std::min(m.find(':') + 1, m.size()));
        while (!m.empty() && m.front() == ' ') m.remove_prefix(1);
        errors.emplace_back(m);
      }
    }
    seen_ = log.size();
    return errors;
  }

  [[noreturn]] void fail(std::string_view doing, const std::vector<std::string>& errors) const {
    throw InputError(fmt::format("{}: Gmsh failed {}: {}", file_, doing, fmt::join(errors, "; ")));
  }

  // Throws InputError with Gmsh's error messages since the last check, if there were any.
  void check(std::string_view doing) {
    const std::vector<std::string> errors = take_errors();
    if (!errors.empty()) fail(doing, errors);
  }

  // Runs a Gmsh call; with AbortOnError = 0 most failures are only logged, but some calls still
  // throw their message as a std::string, and Gmsh's MSH reader lets standard exceptions out on
  // some damaged files (std::bad_array_new_length from a negative count: found by
  // tests/fuzz/fuzz_mesh_reader.cpp). ember's own InputError (read_model) passes through.
  template <class F>
  void run(std::string_view doing, F&& call) {
    try {
      call();
    } catch (const std::string& message) {
      check(doing);
      throw InputError(fmt::format("{}: Gmsh failed {}: {}", file_, doing, message));
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      std::vector<std::string> errors = take_errors();
      errors.push_back(
          fmt::format("Gmsh stopped with {} (a damaged file, or one too large for "
                      "memory)",
                      e.what()));
      fail(doing, errors);
    }
    check(doing);
  }

 private:
  std::string file_;
  std::size_t seen_ = 0;
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string element_name(int type) {
  std::string name;
  int dim = 0, order = 0, n_nodes = 0, n_primary = 0;
  std::vector<double> local;
  gmsh::model::mesh::getElementProperties(type, name, dim, order, n_nodes, local, n_primary);
  return name;
}

// The names of the parameters, in order (a loop, not std::views::keys: clang 14, which builds
// the fuzz targets, cannot compile libstdc++ 12's views).
std::vector<std::string> names_of(const std::map<std::string, double>& parameters) {
  std::vector<std::string> names;
  for (const auto& entry : parameters) names.push_back(entry.first);
  return names;
}

std::vector<std::string> declared_parameters() {
  std::vector<std::string> names;
  gmsh::onelab::getNames(names);
  std::vector<std::string> declared;
  for (const std::string& n : names) {
    if (n.starts_with(parameter_prefix)) declared.push_back(n.substr(parameter_prefix.size()));
  }
  std::sort(declared.begin(), declared.end());
  return declared;
}

// Reads the current Gmsh model into the builder's input.
MeshInput read_model(const std::string& src) {
  MeshInput input;
  input.source = src;

  std::vector<std::size_t> node_tags;
  std::vector<double> coords, parametric;
  gmsh::model::mesh::getNodes(node_tags, coords, parametric, -1, -1, false, false);
  std::unordered_map<std::size_t, int> index_of_tag;
  index_of_tag.reserve(node_tags.size());
  input.points.reserve(node_tags.size());
  double extent = 0.0;
  for (std::size_t i = 0; i < node_tags.size(); ++i) {
    index_of_tag.emplace(node_tags[i], static_cast<int>(i));
    input.points.push_back(Vec3{{coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]}});
    extent = std::max({extent, std::abs(coords[3 * i]), std::abs(coords[3 * i + 1])});
  }
  auto node = [&](std::size_t tag) {
    const auto it = index_of_tag.find(tag);
    if (it == index_of_tag.end()) {
      throw InputError(
          fmt::format("{}: an element refers to node {}, which is not defined", src, tag));
    }
    return it->second;
  };

  std::vector<int> types;
  std::vector<std::vector<std::size_t>> element_tags, element_nodes;
  gmsh::model::mesh::getElements(types, element_tags, element_nodes, 3, -1);
  if (!types.empty()) {
    throw InputError(
        fmt::format("{}: the mesh has 3D elements; only 2D meshes are supported so far", src));
  }
  gmsh::model::mesh::getElements(types, element_tags, element_nodes, 2, -1);
  for (std::size_t t = 0; t < types.size(); ++t) {
    int n_nodes = 0;
    if (types[t] == gmsh_triangle3) {
      n_nodes = 3;
    } else if (types[t] == gmsh_quadrangle4) {
      n_nodes = 4;
    } else {
      int dim = 0, order = 0, n = 0, n_primary = 0;
      std::string name;
      std::vector<double> local;
      gmsh::model::mesh::getElementProperties(types[t], name, dim, order, n, local, n_primary);
      if (order > 1) {
        throw InputError(fmt::format(
            "{}: second-order elements are not supported ({}); mesh with Mesh.ElementOrder = 1",
            src, name));
      }
      throw InputError(fmt::format(
          "{}: unsupported 2D element type '{}'; cells must be triangles or quadrangles", src,
          name));
    }
    const auto& nodes = element_nodes[t];
    for (std::size_t e = 0; e < element_tags[t].size(); ++e) {
      for (int k = 0; k < n_nodes; ++k) {
        input.cell_nodes.push_back(
            node(nodes[e * static_cast<std::size_t>(n_nodes) + static_cast<std::size_t>(k)]));
      }
      input.cell_node_offsets.push_back(static_cast<int>(input.cell_nodes.size()));
    }
  }
  if (input.cell_node_offsets.size() < 2) {
    throw InputError(fmt::format(
        "{}: the mesh has no 2D cells (a .msh written with physical groups keeps only their "
        "elements: add a Physical Surface, or set Mesh.SaveAll = 1)",
        src));
  }

  // ember's 2D meshes lie in the xy plane (z is the depth direction of the coupling).
  for (int v : input.cell_nodes) {
    const Vec3& p = input.points[static_cast<std::size_t>(v)];
    if (std::abs(p[2]) > 1e-9 * std::max(extent, 1.0)) {
      throw InputError(fmt::format(
          "{}: node at ({:.6g}, {:.6g}, {:.6g}) is off the plane z = 0; 2D meshes must lie in "
          "the xy plane",
          src, p[0], p[1], p[2]));
    }
  }

  // Patches: the physical curves, by tag.
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups, 1);
  std::sort(groups.begin(), groups.end());
  for (const auto& [dim, tag] : groups) {
    BoundaryGroup group;
    gmsh::model::getPhysicalName(dim, tag, group.name);
    if (group.name.empty()) {
      throw InputError(fmt::format(
          "{}: physical curve {} has no name; boundary patches are named by their physical "
          "curves: write Physical Curve(\"walls\") = {{...}}",
          src, tag));
    }
    std::vector<int> entities;
    gmsh::model::getEntitiesForPhysicalGroup(dim, tag, entities);
    for (int entity : entities) {
      gmsh::model::mesh::getElements(types, element_tags, element_nodes, 1, entity);
      for (std::size_t t = 0; t < types.size(); ++t) {
        if (types[t] != gmsh_line2) {
          throw InputError(fmt::format(
              "{}: physical curve '{}' has {} elements; only 2-node lines are supported (mesh "
              "with Mesh.ElementOrder = 1: second-order elements are not supported)",
              src, group.name, element_name(types[t])));
        }
        const auto& nodes = element_nodes[t];
        for (std::size_t e = 0; e + 1 < nodes.size(); e += 2) {
          group.edges.push_back({node(nodes[e]), node(nodes[e + 1])});
        }
      }
    }
    input.boundary.push_back(std::move(group));
  }
  return input;
}

}  // namespace

Mesh load_mesh(const std::filesystem::path& file, const std::map<std::string, double>& parameters,
               const LoadOptions& options) {
  const std::string src = file.string();
  const std::string extension = lower(file.extension().string());
  if (extension != ".geo" && extension != ".msh") {
    throw InputError(fmt::format(
        "{}: unsupported mesh file type '{}'; expected .geo (a Gmsh script, meshed on load) or "
        ".msh (a Gmsh mesh)",
        src, file.extension().string()));
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(fmt::format("{}: mesh file does not exist", src));
  }
  if (extension == ".msh" && !parameters.empty()) {
    throw InputError(fmt::format(
        "{}: mesh parameters ({}) apply to .geo files only; a .msh file is already meshed", src,
        fmt::join(names_of(parameters), ", ")));
  }

  const std::lock_guard lock(gmsh_mutex);
  GmshSession gmsh_session(src, options.verbose);
  if (parameters.empty()) {
    gmsh_session.run("to read the file", [&] { gmsh::open(src); });
  } else {
    // The declared parameters are known only once the .geo has run. A first run with the
    // defaults gives their names (its errors count only if the names do not check out: the
    // defaults may be what the parameters fix). Then the database is emptied, so that defaults
    // computed from other parameters (tube_x = bed_width / 2) are recomputed, the user's values
    // are put where DefineConstant[] reads them, and the .geo runs again.
    std::vector<std::string> first_errors;
    try {
      gmsh::open(src);
    } catch (const std::string& message) {
      first_errors.push_back(message);
    }
    for (std::string& e : gmsh_session.take_errors()) first_errors.push_back(std::move(e));
    const std::vector<std::string> declared = declared_parameters();
    for (const std::string& name : names_of(parameters)) {
      if (std::binary_search(declared.begin(), declared.end(), name)) continue;
      if (!first_errors.empty()) gmsh_session.fail("to read the file", first_errors);
      throw InputError(
          fmt::format("{}: unknown mesh parameter '{}'; the file declares: {}", src, name,
                      declared.empty() ? std::string("none (DefineConstant[ name = {default, Name "
                                                     "\"Parameters/name\"} ])")
                                       : fmt::format("{}", fmt::join(declared, ", "))));
    }
    gmsh::onelab::clear();
    for (const auto& [name, value] : parameters) {
      gmsh::onelab::setNumber(std::string(parameter_prefix) + name, {value});
    }
    gmsh_session.run("to read the file", [&] {
      gmsh::clear();
      gmsh::open(src);
    });
  }
  if (extension == ".geo") {
    gmsh_session.run("to mesh the geometry", [&] { gmsh::model::mesh::generate(2); });
  }
  MeshInput input;
  gmsh_session.run("to read the mesh", [&] { input = read_model(src); });
  return build_mesh(std::move(input));
}

}  // namespace ember::mesh
