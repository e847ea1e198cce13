#include <gtest/gtest.h>

#include "core/error.hpp"
#include "io/segments_csv.hpp"
#include "io_test_support.hpp"

namespace ember::io {
namespace {

// The CSV has the header x0,y0,x1,y1,wall and one exact row per segment; odd names are quoted.
TEST(SegmentsCsv, OneRowPerSegmentWithItsWallName) {
  const auto folder = test::fresh_folder();
  const std::vector<std::array<Vec2, 2>> segments{{Vec2{{0.0, 0.0}}, Vec2{{0.15, 0.0}}},
                                                  {Vec2{{0.1, 0.2}}, Vec2{{1.0 / 3.0, 0.75}}}};
  write_segments_csv(folder / "walls.csv", segments, {"bottom", "tube, \"upper\""});
  EXPECT_EQ(test::read_bytes(folder / "walls.csv"),
            "x0,y0,x1,y1,wall\n"
            "0,0,0.15,0,bottom\n"
            "0.1,0.2,0.3333333333333333,0.75,\"tube, \"\"upper\"\"\"\n");
}

// A name list of the wrong length is a programming error, reported before anything is written.
TEST(SegmentsCsv, RefusesMismatchedNames) {
  const auto folder = test::fresh_folder();
  EXPECT_THROW(write_segments_csv(folder / "w.csv", {{Vec2{}, Vec2{}}}, {}), Error);
  EXPECT_FALSE(std::filesystem::exists(folder / "w.csv"));
}

}  // namespace
}  // namespace ember::io
