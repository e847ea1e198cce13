#include "app/mesh_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ostream>

#include "config/case_config.hpp"
#include "io/vtk_mesh.hpp"
#include "mesh/gmsh_reader.hpp"
#include "mesh/mesh_quality.hpp"

namespace ember::app {

int mesh_report(const std::filesystem::path& case_file, const std::filesystem::path& vtu,
                std::ostream& out) {
  const config::CaseConfig c = config::load_case(case_file);
  const mesh::Mesh m = mesh::load_mesh(c.mesh.file, c.mesh.parameters);
  const mesh::MeshQuality q = mesh::mesh_quality(m);
  double smallest = INFINITY, largest = 0;
  for (double v : m.cell_volumes) {
    smallest = std::min(smallest, v);
    largest = std::max(largest, v);
  }
  out << fmt::format("mesh {}\n", c.mesh.file.string());
  out << fmt::format("  cells: {} ({} triangles, {} quadrilaterals, {} other)\n", m.n_cells(),
                     q.triangles, q.quadrilaterals, q.other_cells);
  out << fmt::format("  faces: {} ({} internal), points: {}\n", m.n_faces(), m.n_internal_faces(),
                     m.n_points());
  for (const auto& p : m.patches) out << fmt::format("  patch {}: {} faces\n", p.name, p.size);
  out << fmt::format("  cell area: {:.3g} to {:.3g} m^2\n", smallest, largest);
  out << fmt::format("  non-orthogonality: max {:.2f} deg, mean {:.2f} deg\n",
                     q.max_non_orthogonality, q.mean_non_orthogonality);
  out << fmt::format("  skewness: max {:.3f}\n", q.max_skewness);
  out << fmt::format("  aspect ratio: max {:.2f}\n", q.max_aspect_ratio);
  io::write_mesh_vtu(vtu, m,
                     {{"area", &m.cell_volumes},
                      {"non_orthogonality", &q.cell_non_orthogonality},
                      {"skewness", &q.cell_skewness},
                      {"aspect_ratio", &q.cell_aspect_ratio}});
  out << fmt::format("  written: {}\n", vtu.string());
  return 0;
}

}  // namespace ember::app
