#include "mesh/gmsh_reader.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <gmsh.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string_view>
#include <unordered_map>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "mesh/gmsh_report.hpp"
#include "mesh/mesh_builder.hpp"

// The sanitizers' runtime, when there is one (the fuzz and sanitizer builds): the reading child
// process replaces the death callback, so that a sanitizer report inside Gmsh ends the child only
// (libFuzzer's callback would write the input as a crash of the fuzzing process).
extern "C" void __sanitizer_set_death_callback(void (*callback)()) __attribute__((weak));

namespace ember::mesh {

namespace {

// The onelab prefix of the parameters a .geo declares with DefineConstant[... Name "..."].
constexpr std::string_view parameter_prefix = "Parameters/";

// An open Gmsh session that collects Gmsh's messages. General.AbortOnError = 0: with the API's
// default (throw from inside the .geo parser) a syntax error leaves the parser's input buffer
// behind and every later .geo in the process fails to parse; errors are read from the log.
class GmshSession {
 public:
  GmshSession(std::string file, bool verbose) : file_(std::move(file)) {
    gmsh::initialize(0, nullptr, false);  // no gmshrc: the same mesh on every machine
    gmsh::option::setNumber("General.Terminal", verbose ? 1 : 0);
    gmsh::option::setNumber("General.AbortOnError", 0);
    // Gmsh 4.8's default, said outright: the session runs in a forked child (read_in_child),
    // where an OpenMP team of more threads would wait on the parent's pool, absent there.
    gmsh::option::setNumber("General.NumThreads", 1);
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
  // tests/fuzz/fuzz_mesh_reader.cpp). ember's own InputError passes through.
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

// The blocks of elements of dimension `dim` (entity -1: all of them), with their types' names.
std::vector<GmshElementBlock> element_blocks(int dim, int entity) {
  std::vector<int> types;
  std::vector<std::vector<std::size_t>> element_tags, element_nodes;
  gmsh::model::mesh::getElements(types, element_tags, element_nodes, dim, entity);
  std::vector<GmshElementBlock> blocks(types.size());
  for (std::size_t t = 0; t < types.size(); ++t) {
    GmshElementBlock& b = blocks[t];
    b.type = types[t];
    int element_dim = 0, n_nodes = 0, n_primary = 0;
    std::vector<double> local;
    gmsh::model::mesh::getElementProperties(types[t], b.name, element_dim, b.order, n_nodes, local,
                                            n_primary);
    b.count = element_tags[t].size();
    b.nodes_per_element = static_cast<std::uint64_t>(std::max(n_nodes, 0));
    b.nodes = std::move(element_nodes[t]);
  }
  return blocks;
}

// Runs Gmsh on `src` (in the reading child): reads the file or runs the .geo with `parameters`,
// meshes a .geo, and takes the model's arrays. InputError with Gmsh's messages on failure.
GmshModel run_gmsh(const std::string& src, bool is_geo,
                   const std::map<std::string, double>& parameters, bool verbose) {
  GmshSession gmsh_session(src, verbose);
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
  if (is_geo) {
    gmsh_session.run("to mesh the geometry", [&] { gmsh::model::mesh::generate(2); });
  }
  GmshModel model;
  gmsh_session.run("to read the mesh", [&] {
    std::vector<double> parametric;
    gmsh::model::mesh::getNodes(model.node_tags, model.coords, parametric, -1, -1, false, false);
    model.has_3d_elements = !element_blocks(3, -1).empty();
    model.surface_blocks = element_blocks(2, -1);
    // Patches: the physical curves, by tag.
    gmsh::vectorpair groups;
    gmsh::model::getPhysicalGroups(groups, 1);
    std::sort(groups.begin(), groups.end());
    for (const auto& [dim, tag] : groups) {
      GmshPhysicalCurve curve;
      curve.tag = tag;
      gmsh::model::getPhysicalName(dim, tag, curve.name);
      std::vector<int> entities;
      gmsh::model::getEntitiesForPhysicalGroup(dim, tag, entities);
      for (int entity : entities) {
        for (GmshElementBlock& b : element_blocks(1, entity)) curve.blocks.push_back(std::move(b));
      }
      model.curves.push_back(std::move(curve));
    }
  });
  return model;
}

// ---- The reading child process ---------------------------------------------------------------

// The exit status of a child that could not send its report; 0 when it did.
constexpr int child_write_failed = 1;
constexpr int child_sanitizer_report = 3;

// The child: runs Gmsh, sends its report through `fd`, and leaves with _exit (no exit handlers,
// no static destructors, no stdio buffers flushed twice: they belong to the parent).
[[noreturn]] void reading_child(int fd, pid_t parent, const std::string& src, bool is_geo,
                                const std::map<std::string, double>& parameters, bool verbose) {
  // Gone with the parent (a parent killed while Gmsh reads leaves no orphan at work).
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(child_write_failed);
  // A crash in Gmsh ends the child by its signal, which the parent names: not the handlers of
  // the parent (a fuzzer's or a sanitizer's, which would report it as the parent's own crash).
  for (const int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(s, SIG_DFL);
  // ...reported in words; a core file of Gmsh's reader is of no use to an ember user.
  const rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
  if (__sanitizer_set_death_callback != nullptr) {
    __sanitizer_set_death_callback([] { ::_exit(child_sanitizer_report); });
  }
  std::string report;
  try {
    report = encode_gmsh_model(run_gmsh(src, is_geo, parameters, verbose));
  } catch (const InputError& e) {
    report = encode_gmsh_error(e.what());
  } catch (const std::exception& e) {
    report = encode_gmsh_error(fmt::format("{}: Gmsh failed to read the file: {}", src, e.what()));
  } catch (...) {
    report = encode_gmsh_error(
        fmt::format("{}: Gmsh failed to read the file: an unknown exception", src));
  }
  ::_exit(write_fully(fd, report) == 0 ? 0 : child_write_failed);
}

// Closes a file descriptor on scope exit.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() { close(); }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  [[nodiscard]] int get() const { return fd_; }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

// Runs Gmsh on `src` in a forked child process and returns the model it sends back. Gmsh 4.8's
// MSH reader crashes on some damaged files (tests/fuzz/gmsh_crashes/): in the child, a crash
// becomes an InputError of the parent. The fork comes before ember starts its threads; in a
// process that has some (the tests' OpenMP pool, idle between parallel regions), the child has
// only the calling thread and runs nothing but Gmsh and this file's code, then _exit.
GmshModel read_in_child(const std::string& src, bool is_geo,
                        const std::map<std::string, double>& parameters, bool verbose) {
  const auto system_error = [&](const char* call) {
    const int error = errno;
    return Error(fmt::format("{}: cannot start the process that reads it with Gmsh: {} failed: {}",
                             src, call, std::strerror(error)));
  };
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw system_error("pipe");
  Fd read_end(fds[0]);
  Fd write_end(fds[1]);
  // What the parent's stdio holds would otherwise be written twice, if the child flushed it.
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw system_error("fork");
  if (pid == 0) {
    read_end.close();
    reading_child(write_end.get(), parent, src, is_geo, parameters, verbose);
  }
  write_end.close();

  std::string bytes;
  std::string read_failure;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(read_end.get(), buffer, sizeof buffer);
    if (n > 0) {
      bytes.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0) {
      break;
    } else if (errno != EINTR) {
      read_failure = std::strerror(errno);
      break;
    }
  }
  read_end.close();
  if (!read_failure.empty()) ::kill(pid, SIGKILL);  // the report is lost: do not wait on Gmsh
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw system_error("waitpid");
  }

  const auto damaged = [&](const std::string& what) {
    return InputError(fmt::format(
        "{}: Gmsh failed to read the file: {}; the file is likely damaged, or not a mesh Gmsh can "
        "read",
        src, what));
  };
  if (WIFSIGNALED(status)) {
    const int s = WTERMSIG(status);
    const char* abbrev = ::sigabbrev_np(s);
    const char* description = ::sigdescr_np(s);
    throw damaged(fmt::format("Gmsh crashed (its process was killed by SIG{}, {})",
                              abbrev != nullptr ? abbrev : std::to_string(s).c_str(),
                              description != nullptr ? description : "unknown signal"));
  }
  if (!read_failure.empty()) {
    throw Error(fmt::format("{}: reading Gmsh's answer failed: {}", src, read_failure));
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code != 0) {
    throw damaged(
        fmt::format("Gmsh's process stopped with exit status {}{} before it sent the mesh", code,
                    code == child_sanitizer_report ? " (a sanitizer report, above)" : ""));
  }
  GmshReport report;
  try {
    report = decode_gmsh_report(bytes);
  } catch (const MalformedGmshReport& e) {
    throw damaged(fmt::format("Gmsh's process sent a malformed answer of {} bytes ({})",
                              bytes.size(), e.what()));
  }
  if (!report.error.empty()) throw InputError(report.error);
  return std::move(report.model);
}

// Turns Gmsh's arrays into the builder's input, with ember's checks of what Gmsh gave.
MeshInput read_model(const GmshModel& model, const std::string& src) {
  MeshInput input;
  input.source = src;

  const std::vector<std::size_t>& node_tags = model.node_tags;
  const std::vector<double>& coords = model.coords;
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

  if (model.has_3d_elements) {
    throw InputError(
        fmt::format("{}: the mesh has 3D elements; only 2D meshes are supported so far", src));
  }
  for (const GmshElementBlock& block : model.surface_blocks) {
    if (block.type != gmsh_triangle3 && block.type != gmsh_quadrangle4) {
      if (block.order > 1) {
        throw InputError(fmt::format(
            "{}: second-order elements are not supported ({}); mesh with Mesh.ElementOrder = 1",
            src, block.name));
      }
      throw InputError(fmt::format(
          "{}: unsupported 2D element type '{}'; cells must be triangles or quadrangles", src,
          block.name));
    }
    const std::size_t n_nodes = block.nodes_per_element;
    for (std::size_t e = 0; e < block.count; ++e) {
      for (std::size_t k = 0; k < n_nodes; ++k) {
        input.cell_nodes.push_back(node(block.nodes[e * n_nodes + k]));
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
  for (const GmshPhysicalCurve& curve : model.curves) {
    BoundaryGroup group;
    group.name = curve.name;
    if (group.name.empty()) {
      throw InputError(fmt::format(
          "{}: physical curve {} has no name; boundary patches are named by their physical "
          "curves: write Physical Curve(\"walls\") = {{...}}",
          src, curve.tag));
    }
    for (const GmshElementBlock& block : curve.blocks) {
      if (block.type != gmsh_line2) {
        throw InputError(fmt::format(
            "{}: physical curve '{}' has {} elements; only 2-node lines are supported (mesh "
            "with Mesh.ElementOrder = 1: second-order elements are not supported)",
            src, group.name, block.name));
      }
      const auto& nodes = block.nodes;
      for (std::size_t e = 0; e + 1 < nodes.size(); e += 2) {
        group.edges.push_back({node(nodes[e]), node(nodes[e + 1])});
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
  const GmshModel model = read_in_child(src, extension == ".geo", parameters, options.verbose);
  MeshInput input = read_model(model, src);
  canonical_order(input);
  return build_mesh(std::move(input));
}

}  // namespace ember::mesh
