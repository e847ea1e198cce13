#include "io/vtk_particles.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "io/vtk_appended.hpp"

namespace ember::io {

using vtk::appended;
using vtk::AppendedArray;

void write_particles_vtp(const std::filesystem::path& path, const dem::ParticleStore<2>& particles,
                         double time) {
  const std::size_t n = particles.size();

  // Interleave into the 3-component layouts VTK expects (2D data lives in the z = 0 plane).
  std::vector<double> points(3 * n, 0.0), velocity(3 * n, 0.0), angular_velocity(3 * n, 0.0);
  std::vector<double> diameter(n);
  std::vector<std::int64_t> connectivity(n), offsets(n);
  for (std::size_t i = 0; i < n; ++i) {
    points[3 * i] = particles.x[0][i];
    points[3 * i + 1] = particles.x[1][i];
    velocity[3 * i] = particles.v[0][i];
    velocity[3 * i + 1] = particles.v[1][i];
    angular_velocity[3 * i + 2] = particles.omega[i];
    diameter[i] = 2.0 * particles.radius[i];
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);  // end of each cell's connectivity
  }
  const std::vector<double> time_value{time};

  const AppendedArray field_data[] = {appended("Float64", "TimeValue", 1, time_value)};
  const AppendedArray point_data[] = {
      appended("Float64", "velocity", 3, velocity),
      appended("Float64", "angular_velocity", 3, angular_velocity),
      appended("Float64", "diameter", 1, diameter),
      appended("Float64", "temperature", 1, particles.temperature),
      appended("Int64", "id", 1, particles.id),
  };
  const AppendedArray point_array[] = {appended("Float64", "Points", 3, points)};
  const AppendedArray verts[] = {appended("Int64", "connectivity", 1, connectivity),
                                 appended("Int64", "offsets", 1, offsets)};

  write_file_atomically(path, [&](std::ostream& out) {
    vtk::AppendedBlock block;
    out << block.begin("PolyData", field_data)
        << fmt::format(
               "    <Piece NumberOfPoints=\"{0}\" NumberOfVerts=\"{0}\" NumberOfLines=\"0\" "
               "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
               n)
        << "      <PointData Scalars=\"temperature\" Vectors=\"velocity\">\n"
        << block.tags(point_data, "        ")
        << "      </PointData>\n"
           "      <Points>\n"
        << block.tags(point_array, "        ")
        << "      </Points>\n"
           "      <Verts>\n"
        << block.tags(verts, "        ")
        << "      </Verts>\n"
           "    </Piece>\n";
    block.end(out, "PolyData");
  });
}

}  // namespace ember::io
