#include <gtest/gtest.h>

#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/restart.hpp"
#include "io_test_support.hpp"

namespace ember::io {
namespace {

std::vector<std::string> files_in(const std::filesystem::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    names.push_back(entry.path().filename().string());
  }
  return names;
}

// A stream writer that throws halfway leaves the old file as it was and no temporary behind.
TEST(AtomicWrite, ThrowingStreamWriterLeavesTargetUnchanged) {
  const auto folder = test::fresh_folder();
  const auto path = folder / "out.vtp";
  std::ofstream(path) << "old content";
  EXPECT_THROW(write_file_atomically(path,
                                     [](std::ostream& out) {
                                       out << "half of the new content";
                                       throw std::runtime_error("disk on fire");
                                     }),
               std::runtime_error);
  EXPECT_EQ(test::read_bytes(path), "old content");
  EXPECT_EQ(files_in(folder), std::vector<std::string>{"out.vtp"});
}

// The same for writers that need a file name (HDF5), after they created the temporary.
TEST(AtomicWrite, ThrowingPathWriterLeavesTargetUnchanged) {
  const auto folder = test::fresh_folder();
  const auto path = folder / "bed.h5";
  std::ofstream(path) << "old content";
  EXPECT_THROW(write_path_atomically(path,
                                     [](const std::filesystem::path& tmp) {
                                       std::ofstream(tmp) << "partial";
                                       throw std::runtime_error("killed");
                                     }),
               std::runtime_error);
  EXPECT_EQ(test::read_bytes(path), "old content");
  EXPECT_EQ(files_in(folder), std::vector<std::string>{"bed.h5"});
}

// A restart whose writing fails inside HDF5 (an extra placed under a dataset) keeps the previous
// restart intact and readable, and leaves no temporary.
TEST(AtomicWrite, FailingRestartWriteKeepsThePreviousRestart) {
  const auto folder = test::fresh_folder();
  const auto path = folder / "bed.h5";
  write_restart(path, test::sample_particles(3), {1.0, 10, "a", "b"});
  const std::string before = test::read_bytes(path);
  RestartExtras extras;
  extras.real["contacts/a"] = {1.0};
  extras.real["contacts/a/b"] = {2.0};  // "contacts/a" is a dataset, not a group
  EXPECT_THROW(write_restart(path, test::sample_particles(5), {2.0, 20, "a", "b"}, extras), Error);
  EXPECT_EQ(test::read_bytes(path), before);
  EXPECT_EQ(read_restart(path).particles.size(), 3u);
  EXPECT_EQ(files_in(folder), std::vector<std::string>{"bed.h5"});
}

}  // namespace
}  // namespace ember::io
