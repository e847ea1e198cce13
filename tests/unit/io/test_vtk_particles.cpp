#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "io/vtk_particles.hpp"
#include "io_test_support.hpp"

namespace ember::io {
namespace {

// What a reader of the VTK XML format sees: each DataArray's attributes and its appended bytes.
struct ParsedVtp {
  std::string header;  // the XML before the appended block
  std::map<std::string, std::map<std::string, std::string>> arrays;  // Name -> attributes
  std::map<std::string, std::string> bytes;                          // Name -> raw data
};

ParsedVtp parse_vtp(const std::string& file) {
  ParsedVtp parsed;
  const std::string marker = "<AppendedData encoding=\"raw\">";
  const std::size_t appended = file.find(marker);
  EXPECT_NE(appended, std::string::npos);
  parsed.header = file.substr(0, appended);
  const std::size_t base = file.find('_', appended + marker.size()) + 1;  // offsets count from here

  const std::regex tag(R"(<DataArray([^>]*)/>)");
  const std::regex attribute(R"re((\w+)="([^"]*)")re");
  std::uint64_t expected_offset = 0;
  for (auto t = std::sregex_iterator(parsed.header.begin(), parsed.header.end(), tag);
       t != std::sregex_iterator(); ++t) {
    std::map<std::string, std::string> attrs;
    const std::string body = (*t)[1];
    for (auto a = std::sregex_iterator(body.begin(), body.end(), attribute);
         a != std::sregex_iterator(); ++a) {
      attrs[(*a)[1]] = (*a)[2];
    }
    const std::uint64_t offset = std::stoull(attrs.at("offset"));
    EXPECT_EQ(offset, expected_offset) << "arrays are packed back to back, in header order";
    std::uint64_t count = 0;
    std::memcpy(&count, file.data() + base + offset, sizeof(count));
    parsed.bytes[attrs.at("Name")] = file.substr(base + offset + sizeof(count), count);
    expected_offset = offset + sizeof(count) + count;
    parsed.arrays[attrs.at("Name")] = attrs;
  }
  EXPECT_EQ(file.substr(base + expected_offset), "\n  </AppendedData>\n</VTKFile>\n");
  return parsed;
}

template <typename T>
std::vector<T> values_of(const ParsedVtp& vtp, const std::string& name) {
  const std::string& raw = vtp.bytes.at(name);
  EXPECT_EQ(raw.size() % sizeof(T), 0u);
  std::vector<T> out(raw.size() / sizeof(T));
  std::memcpy(out.data(), raw.data(), raw.size());
  return out;
}

// Round trip: every array the writer stores is found by name in the header, with the declared
// type and component count, and reads back bit for bit from its offset in the appended block.
TEST(VtkParticles, RoundTripThroughTheXmlHeaderAndAppendedBlock) {
  const auto folder = test::fresh_folder();
  const auto particles = test::sample_particles(5);
  write_particles_vtp(folder / "p.vtp", particles, 1.25);
  const ParsedVtp vtp = parse_vtp(test::read_bytes(folder / "p.vtp"));

  EXPECT_NE(vtp.header.find(R"(<VTKFile type="PolyData" version="1.0" )"
                            R"(byte_order="LittleEndian" header_type="UInt64">)"),
            std::string::npos);
  EXPECT_NE(vtp.header.find(R"(NumberOfPoints="5" NumberOfVerts="5")"), std::string::npos);
  const std::map<std::string, std::pair<std::string, std::string>> declared{
      {"Points", {"Float64", "3"}},           {"velocity", {"Float64", "3"}},
      {"angular_velocity", {"Float64", "3"}}, {"diameter", {"Float64", "1"}},
      {"temperature", {"Float64", "1"}},      {"id", {"Int64", "1"}},
      {"connectivity", {"Int64", "1"}},       {"offsets", {"Int64", "1"}},
      {"TimeValue", {"Float64", "1"}}};
  for (const auto& [name, type] : declared) {
    ASSERT_TRUE(vtp.arrays.contains(name)) << name;
    EXPECT_EQ(vtp.arrays.at(name).at("type"), type.first) << name;
    EXPECT_EQ(vtp.arrays.at(name).at("NumberOfComponents"), type.second) << name;
    EXPECT_EQ(vtp.arrays.at(name).at("format"), "appended") << name;
  }

  const auto points = values_of<double>(vtp, "Points");
  const auto velocity = values_of<double>(vtp, "velocity");
  const auto angular = values_of<double>(vtp, "angular_velocity");
  const auto diameter = values_of<double>(vtp, "diameter");
  const auto temperature = values_of<double>(vtp, "temperature");
  const auto id = values_of<std::int64_t>(vtp, "id");
  const auto connectivity = values_of<std::int64_t>(vtp, "connectivity");
  const auto offsets = values_of<std::int64_t>(vtp, "offsets");
  ASSERT_EQ(points.size(), 15u);
  ASSERT_EQ(id.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(points[3 * i], particles.x[0][i]);
    EXPECT_EQ(points[3 * i + 1], particles.x[1][i]);
    EXPECT_EQ(points[3 * i + 2], 0.0);
    EXPECT_EQ(velocity[3 * i], particles.v[0][i]);
    EXPECT_EQ(velocity[3 * i + 1], particles.v[1][i]);
    EXPECT_EQ(velocity[3 * i + 2], 0.0);
    EXPECT_EQ(angular[3 * i], 0.0);
    EXPECT_EQ(angular[3 * i + 2], particles.omega[i]);
    EXPECT_EQ(diameter[i], 2.0 * particles.radius[i]);
    EXPECT_EQ(temperature[i], particles.temperature[i]);
    EXPECT_EQ(id[i], particles.id[i]);
    EXPECT_EQ(connectivity[i], static_cast<std::int64_t>(i));
    EXPECT_EQ(offsets[i], static_cast<std::int64_t>(i + 1));
  }
  EXPECT_EQ(values_of<double>(vtp, "TimeValue"), std::vector<double>{1.25});
}

// An empty bed still gives a well-formed file with zero points and empty arrays.
TEST(VtkParticles, EmptyStoreGivesAWellFormedFile) {
  const auto folder = test::fresh_folder();
  write_particles_vtp(folder / "empty.vtp", dem::ParticleStore<2>{}, 0.0);
  const ParsedVtp vtp = parse_vtp(test::read_bytes(folder / "empty.vtp"));
  EXPECT_NE(vtp.header.find(R"(NumberOfPoints="0")"), std::string::npos);
  EXPECT_TRUE(vtp.bytes.at("Points").empty());
  EXPECT_TRUE(vtp.bytes.at("id").empty());
}

}  // namespace
}  // namespace ember::io
