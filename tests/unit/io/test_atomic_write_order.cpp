// The order of the system calls that make a write atomic and durable: fsync of the temporary
// before the rename that puts it in place, then fsync of the folder (so that the new name is on
// the disk too). Without the first, a crash after the rename can leave an empty or partial file
// under the final name on ext4/xfs (delayed allocation); without the second, the old name.
//
// This executable defines fsync() and rename() itself: the dynamic linker then sends every call
// to them here (symbol interposition: the executable comes first in the lookup order), where
// they are recorded and passed on to the kernel. It holds only these tests, so that no other
// test runs with the wrappers.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io_test_support.hpp"

namespace {

bool recording = false;
std::vector<std::string> calls;  // "fsync <path>", "rename <from> -> <to>"

std::string path_of_fd(int fd) {
  std::error_code ec;
  return std::filesystem::read_symlink("/proc/self/fd/" + std::to_string(fd), ec).string();
}

}  // namespace

extern "C" int fsync(int fd) {
  if (recording) calls.push_back("fsync " + path_of_fd(fd));
  return static_cast<int>(::syscall(SYS_fsync, fd));
}

extern "C" int rename(const char* from, const char* to) noexcept {
  if (recording) calls.push_back(std::string("rename ") + from + " -> " + to);
  return static_cast<int>(::syscall(SYS_renameat, AT_FDCWD, from, AT_FDCWD, to));
}

namespace ember::io {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> recorded(const std::function<void()>& write) {
  calls.clear();
  recording = true;
  write();
  recording = false;
  return calls;
}

// The expected sequence, from atomic_file.hpp's contract.
std::vector<std::string> expected_calls(const fs::path& path) {
  const fs::path tmp = atomic_temporary_path(path);
  return {"fsync " + tmp.string(), "rename " + tmp.string() + " -> " + path.string(),
          "fsync " + path.parent_path().string()};
}

TEST(AtomicWriteOrder, StreamWriterSyncsFileThenRenamesThenSyncsFolder) {
  const fs::path folder = fs::canonical(test::fresh_folder());
  const fs::path path = folder / "summary.json";
  EXPECT_EQ(recorded([&] { write_file_atomically(path, [](std::ostream& o) { o << "{}\n"; }); }),
            expected_calls(path));
  EXPECT_EQ(test::read_bytes(path), "{}\n");
}

TEST(AtomicWriteOrder, CheckpointWriterSyncsFileThenRenamesThenSyncsFolder) {
  const fs::path folder = fs::canonical(test::fresh_folder());
  const fs::path path = checkpoint_path(folder, 7);
  // HDF5 itself calls no fsync (its sec2 driver only writes): the three calls are ours.
  EXPECT_EQ(recorded([&] {
              write_checkpoint(path, test::sample_particles(5), {0.5, 7, "c", "name: c\n"}, {},
                               {.run_step = 7});
            }),
            expected_calls(path));
  EXPECT_EQ(read_checkpoint(path).state.run_step, 7);
}

}  // namespace
}  // namespace ember::io
