// libFuzzer target for the mesh reader (mesh::load_mesh) on .msh text: Gmsh parses the file in
// load_mesh's child process and sends the model's arrays back, ember decodes them, reads the
// model (read_model in gmsh_reader.cpp) and builds and checks the face-addressed mesh
// (build_mesh). Expected outcomes: a Mesh, or ember::InputError, which is also what a crash inside
// Gmsh's own reader gives (tests/fuzz/gmsh_crashes/). A crash, a sanitizer report, another
// exception, a hang or a leak (Gmsh's own are suppressed by tools/lsan.supp) in this process is a
// finding.
//
// Gmsh is not instrumented (Debian's libgmsh) and runs in the child, whose coverage does not come
// back: coverage guides the fuzzer through ember's side in this process (decoding, read_model,
// build_mesh); Gmsh's parser is exercised, not explored.
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "core/error.hpp"
#include "fuzz_support.hpp"
#include "mesh/gmsh_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = ember::fuzz::work_folder("mesh_reader") / "mesh.msh";
  ember::fuzz::write_input(file, data, size);
  try {
    const ember::mesh::Mesh mesh = ember::mesh::load_mesh(file);
    (void)mesh;
  } catch (const ember::InputError&) {
    // refused with a message: the expected outcome for bad input
  }
  return 0;
}
