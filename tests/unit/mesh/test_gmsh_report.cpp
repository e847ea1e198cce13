// The report that the Gmsh child process sends back (mesh/gmsh_report.hpp): a model and an error
// go through unchanged, and whatever a dying or misbehaving child leaves in the pipe (a cut-off
// report, changed bytes, huge counts) is MalformedGmshReport, never a crash or a huge allocation.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>

#include "mesh/gmsh_report.hpp"

namespace ember::mesh {
namespace {

using ::testing::HasSubstr;

GmshModel small_model() {
  GmshModel m;
  m.node_tags = {1, 2, 3, 4};
  m.coords = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  m.surface_blocks.push_back({gmsh_triangle3, "Triangle 3", 1, 2, 3, {1, 2, 3, 1, 3, 4}});
  GmshPhysicalCurve walls{7, "walls", {}};
  walls.blocks.push_back({gmsh_line2, "Line 2", 1, 2, 2, {1, 2, 2, 3}});
  walls.blocks.push_back({gmsh_line2, "Line 2", 1, 2, 2, {3, 4, 4, 1}});
  m.curves.push_back(walls);
  return m;
}

TEST(GmshReport, ModelGoesThroughUnchanged) {
  const GmshModel m = small_model();
  const GmshReport r = decode_gmsh_report(encode_gmsh_model(m));
  EXPECT_TRUE(r.error.empty());
  EXPECT_EQ(r.model.node_tags, m.node_tags);
  EXPECT_EQ(r.model.coords, m.coords);
  EXPECT_FALSE(r.model.has_3d_elements);
  ASSERT_EQ(r.model.surface_blocks.size(), 1u);
  EXPECT_EQ(r.model.surface_blocks[0].name, "Triangle 3");
  EXPECT_EQ(r.model.surface_blocks[0].nodes, m.surface_blocks[0].nodes);
  ASSERT_EQ(r.model.curves.size(), 1u);
  EXPECT_EQ(r.model.curves[0].tag, 7);
  EXPECT_EQ(r.model.curves[0].name, "walls");
  ASSERT_EQ(r.model.curves[0].blocks.size(), 2u);
  EXPECT_EQ(r.model.curves[0].blocks[1].nodes, m.curves[0].blocks[1].nodes);
}

TEST(GmshReport, ErrorGoesThroughUnchanged) {
  const std::string message = "square.geo: Gmsh failed to read the file: 'square.geo', line 3";
  const GmshReport r = decode_gmsh_report(encode_gmsh_error(message));
  EXPECT_EQ(r.error, message);
}

// A child killed mid-write leaves any prefix of its report.
TEST(GmshReport, EveryCutOffReportIsMalformed) {
  for (const std::string& bytes : {encode_gmsh_model(small_model()), encode_gmsh_error("x: y")}) {
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      EXPECT_THROW((void)decode_gmsh_report(std::string_view(bytes).substr(0, n)),
                   MalformedGmshReport)
          << n << " of " << bytes.size() << " bytes";
    }
    EXPECT_THROW((void)decode_gmsh_report(bytes + "z"), MalformedGmshReport);
  }
}

// Any byte changed, and random bytes: decoded or refused, nothing else (the sanitizer build
// checks that no read goes past the end).
TEST(GmshReport, ChangedBytesAreDecodedOrRefused) {
  const std::string good = encode_gmsh_model(small_model());
  std::mt19937 random(5);
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (int trial = 0; trial < 4; ++trial) {
      std::string bytes = good;
      bytes[i] = static_cast<char>(random());
      try {
        (void)decode_gmsh_report(bytes);
      } catch (const MalformedGmshReport&) {
      }
    }
  }
  for (int trial = 0; trial < 200; ++trial) {
    std::string bytes(random() % 200, '\0');
    for (char& c : bytes) c = static_cast<char>(random());
    EXPECT_THROW((void)decode_gmsh_report(bytes), MalformedGmshReport);
  }
  EXPECT_THAT(
      [] {
        try {
          (void)decode_gmsh_report("");
        } catch (const MalformedGmshReport& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr("empty"));
}

// A count of 2^60 node tags in a report of a few bytes: refused before anything is allocated.
TEST(GmshReport, HugeCountsAreRefused) {
  std::string bytes = encode_gmsh_model(GmshModel{});
  const std::uint64_t huge = std::uint64_t{1} << 60;
  std::memcpy(bytes.data() + 8, &huge, sizeof huge);  // after the magic number and the kind
  try {
    (void)decode_gmsh_report(bytes);
    FAIL() << "decoded";
  } catch (const MalformedGmshReport& e) {
    EXPECT_THAT(e.what(), HasSubstr("node tags count 1152921504606846976, more than it holds"));
  }
}

// The node tags of a block must be its count times the nodes of its type.
TEST(GmshReport, BlockWithTooFewNodesIsRefused) {
  GmshModel m = small_model();
  m.surface_blocks[0].nodes.pop_back();
  EXPECT_THROW((void)decode_gmsh_report(encode_gmsh_model(m)), MalformedGmshReport);
  m = small_model();
  m.surface_blocks[0].nodes_per_element = 2;  // a triangle has 3
  m.surface_blocks[0].count = 3;
  EXPECT_THROW((void)decode_gmsh_report(encode_gmsh_model(m)), MalformedGmshReport);
}

}  // namespace
}  // namespace ember::mesh
