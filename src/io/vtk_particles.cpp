#include "io/vtk_particles.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"

namespace ember::io {
namespace {

// The raw appended block holds the arrays in memory order; the file says LittleEndian.
static_assert(std::endian::native == std::endian::little,
              "the .vtp writer stores native bytes and declares them little-endian");

// One array of the appended block: its XML description and its bytes.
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

}  // namespace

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
    // Offsets count from the byte after '_'; each array is a UInt64 byte count then its bytes.
    std::uint64_t offset = 0;
    std::vector<const AppendedArray*> order;
    const auto tags = [&](const auto& arrays, const char* indent) {
      std::string xml;
      for (const auto& a : arrays) {
        xml += fmt::format("{}<DataArray {} format=\"appended\" offset=\"{}\"/>\n", indent,
                           a.xml_attributes, offset);
        offset += sizeof(std::uint64_t) + a.bytes;
        order.push_back(&a);
      }
      return xml;
    };
    out << "<?xml version=\"1.0\"?>\n"
           "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt64\">\n"
           "  <PolyData>\n"
           "    <FieldData>\n"
        << tags(field_data, "      ") << "    </FieldData>\n"
        << fmt::format(
               "    <Piece NumberOfPoints=\"{0}\" NumberOfVerts=\"{0}\" NumberOfLines=\"0\" "
               "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
               n)
        << "      <PointData Scalars=\"temperature\" Vectors=\"velocity\">\n"
        << tags(point_data, "        ")
        << "      </PointData>\n"
           "      <Points>\n"
        << tags(point_array, "        ")
        << "      </Points>\n"
           "      <Verts>\n"
        << tags(verts, "        ")
        << "      </Verts>\n"
           "    </Piece>\n"
           "  </PolyData>\n"
           "  <AppendedData encoding=\"raw\">\n"
           "   _";
    for (const AppendedArray* a : order) {
      out.write(reinterpret_cast<const char*>(&a->bytes), sizeof(a->bytes));
      out.write(a->data, static_cast<std::streamsize>(a->bytes));
    }
    out << "\n  </AppendedData>\n"
           "</VTKFile>\n";
  });
}

}  // namespace ember::io
