#include <fmt/format.h>
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "core/error.hpp"
#include "io/pvd_series.hpp"
#include "io_test_support.hpp"

namespace ember::io {
namespace {

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// After several adds the .pvd lists every entry in order, in a complete Collection document.
TEST(PvdSeries, ListsEveryEntryInAWellFormedCollection) {
  const auto folder = test::fresh_folder();
  PvdSeries series(folder / "particles.pvd");
  for (int k = 0; k < 4; ++k) {
    series.add(0.1 * k, fmt::format("particles/p_{}.vtp", k));
  }
  const std::string text = test::read_bytes(folder / "particles.pvd");
  EXPECT_EQ(text.rfind("<?xml version=\"1.0\"?>\n", 0), 0u);
  EXPECT_NE(text.find(R"(<VTKFile type="Collection")"), std::string::npos);
  EXPECT_EQ(count_of(text, "<Collection>"), 1u);
  EXPECT_EQ(count_of(text, "</Collection>"), 1u);
  EXPECT_TRUE(text.ends_with("</VTKFile>\n"));
  EXPECT_EQ(count_of(text, "<DataSet "), 4u);
  EXPECT_EQ(count_of(text, "/>"), 4u);  // every DataSet tag closed
  EXPECT_NE(text.find(R"(<DataSet timestep="0.30000000000000004" group="" part="0" )"
                      R"(file="particles/p_3.vtp"/>)"),
            std::string::npos);
  EXPECT_LT(text.find("p_0.vtp"), text.find("p_1.vtp"));
  EXPECT_LT(text.find("p_2.vtp"), text.find("p_3.vtp"));
}

// A resumed run reads the entries back exactly (times bit for bit, names unescaped) and appends.
TEST(PvdSeries, ResumeKeepsTheExistingEntries) {
  const auto folder = test::fresh_folder();
  {
    PvdSeries series(folder / "s.pvd");
    series.add(1.0 / 3.0, "a.vtp");
    series.add(2.0 / 3.0, "odd & \"named\" <file>.vtp");
  }
  PvdSeries resumed = PvdSeries::resume(folder / "s.pvd");
  ASSERT_EQ(resumed.entries().size(), 2u);
  EXPECT_EQ(resumed.entries()[0].time, 1.0 / 3.0);
  EXPECT_EQ(resumed.entries()[0].file, "a.vtp");
  EXPECT_EQ(resumed.entries()[1].time, 2.0 / 3.0);
  EXPECT_EQ(resumed.entries()[1].file, "odd & \"named\" <file>.vtp");

  resumed.add(1.0, "c.vtp");
  const PvdSeries again = PvdSeries::resume(folder / "s.pvd");
  ASSERT_EQ(again.entries().size(), 3u);
  EXPECT_EQ(again.entries()[2].file, "c.vtp");
}

// Resuming from a missing .pvd starts empty; drop_after forgets entries past the restart time.
TEST(PvdSeries, ResumeFromNothingAndDropLaterEntries) {
  const auto folder = test::fresh_folder();
  PvdSeries series = PvdSeries::resume(folder / "new.pvd");
  EXPECT_TRUE(series.entries().empty());
  EXPECT_FALSE(std::filesystem::exists(folder / "new.pvd"));
  for (int k = 0; k < 5; ++k) series.add(k, fmt::format("f{}.vtp", k));
  series.drop_after(2.0);
  EXPECT_EQ(PvdSeries::resume(folder / "new.pvd").entries().size(), 3u);
}

// A file that is not a .pvd collection is refused with the file's name.
TEST(PvdSeries, ResumeRefusesAFileThatIsNotAPvd) {
  const auto folder = test::fresh_folder();
  std::ofstream(folder / "bad.pvd") << "hello";
  try {
    (void)PvdSeries::resume(folder / "bad.pvd");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              (folder / "bad.pvd").string() + ": not a ParaView .pvd collection");
  }
}

}  // namespace
}  // namespace ember::io
