// Writes the operating system refuses (issue 5: a full disk, a size limit, a failing device):
// the message names the file and the cause, and neither the stream writer nor the HDF5
// checkpoint writer leaves a partial file under the final name or a temporary behind.
//
// A full disk cannot be made on demand without root, so the tests provoke the same path with a
// file size limit: a forked child sets RLIMIT_FSIZE and ignores SIGXFSZ, and then write(2) fails
// with EFBIG past the limit (POSIX setrlimit, Linux's setrlimit(2) man page).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/csv_series.hpp"
#include "io_test_support.hpp"

namespace ember::io {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> files_in(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

struct ChildResult {
  int exit_code = -1;   // 0: `work` returned; 1: it threw WriteError; 2: another exception
  std::string message;  // what() of the exception
};

// Runs `work` in a forked child whose files may not grow past `limit` bytes.
ChildResult run_with_file_size_limit(rlim_t limit, const std::function<void()>& work) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::close(pipe_fds[0]);
    ::signal(SIGXFSZ, SIG_IGN);  // write(2) then fails with EFBIG instead of killing us
    const rlimit r{limit, limit};
    ::setrlimit(RLIMIT_FSIZE, &r);
    int code = 0;
    std::string message;
    try {
      work();
    } catch (const WriteError& e) {
      code = 1;
      message = e.what();
    } catch (const std::exception& e) {
      code = 2;
      message = e.what();
    }
    [[maybe_unused]] const ssize_t n = ::write(pipe_fds[1], message.data(), message.size());
    ::close(pipe_fds[1]);
    // exit, not _exit: HDF5's clean-up at exit runs too (and must not crash); gtest's teardown
    // is not an exit handler.
    std::exit(code);
  }
  ::close(pipe_fds[1]);
  ChildResult result;
  char buffer[4096];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0;) {
    result.message.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(pipe_fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 100 + WTERMSIG(status);
  return result;
}

TEST(WriteFailures, CausesAreSaidInWords) {
  // The words are ours (atomic_file.cpp); the errno names are POSIX's.
  EXPECT_NE(write_failure_cause(ENOSPC).find("no space left on device (ENOSPC)"),
            std::string::npos);
  EXPECT_NE(write_failure_cause(EFBIG).find("file too large (EFBIG)"), std::string::npos);
  EXPECT_NE(write_failure_cause(EIO).find("input/output error (EIO)"), std::string::npos);
  EXPECT_NE(write_failure_cause(EDQUOT).find("disk quota exceeded (EDQUOT)"), std::string::npos);
  const WriteError e("/some/folder/out.vtp", ENOSPC);
  EXPECT_EQ(std::string(e.what()).rfind("cannot write '/some/folder/out.vtp': no space left", 0),
            0u);
  EXPECT_EQ(e.error_number(), ENOSPC);
}

// A stream writer that runs into the limit: WriteError naming the file and EFBIG; the earlier
// file is unchanged and no temporary is left.
TEST(WriteFailures, StreamWriterPastTheFileSizeLimit) {
  const fs::path folder = test::fresh_folder();
  const fs::path path = folder / "particles_0001.vtp";
  write_file_atomically(path, [](std::ostream& out) { out << "the earlier file\n"; });
  // Small writes through the buffer and one large block written straight out, each past the
  // limit of 100000 bytes.
  for (const std::size_t block : {std::size_t{1}, std::size_t{1} << 20}) {
    const ChildResult r = run_with_file_size_limit(100000, [&] {
      write_file_atomically(path, [&](std::ostream& out) {
        const std::string chunk(block, 'x');
        for (std::size_t written = 0; written < 2'000'000; written += block) out << chunk;
      });
    });
    EXPECT_EQ(r.exit_code, 1) << r.message;
    EXPECT_NE(r.message.find("cannot write '" + path.string() + "'"), std::string::npos)
        << r.message;
    EXPECT_NE(r.message.find("file too large (EFBIG)"), std::string::npos) << r.message;
    EXPECT_EQ(test::read_bytes(path), "the earlier file\n");
    EXPECT_EQ(files_in(folder), std::vector<std::string>{"particles_0001.vtp"});
  }
}

// The HDF5 checkpoint writer under limits spread over the whole size of the new file (it is
// made in memory and written by write_file_atomically: the refusal may come at any block): each
// fails with WriteError naming the checkpoint and EFBIG, and the earlier checkpoint stays whole
// and loadable. A child that exits normally afterwards (exit, not _exit) shows that nothing is
// left broken for HDF5's own clean-up at exit (HDF5 1.10 crashed there after a failed
// H5Fclose on a full disk, when it wrote the file itself).
TEST(WriteFailures, CheckpointWriterPastTheFileSizeLimit) {
  const fs::path folder = test::fresh_folder();
  const fs::path earlier = checkpoint_path(folder, 100);
  const auto small = test::sample_particles(10);
  write_checkpoint(earlier, small, {1.0, 100, "case", "name: case\n"}, {}, {.run_step = 100});
  const std::string earlier_bytes = test::read_bytes(earlier);

  const fs::path path = checkpoint_path(folder, 200);
  const auto big = test::sample_particles(20000);  // 11 arrays of 20000: about 1.8 MB
  const RestartInfo info{2.0, 200, "case", "name: case\n"};
  const auto write = [&] { write_checkpoint(path, big, info, {}, {.run_step = 200}); };
  write();  // its full size, to spread the limits over; then it is taken away again
  const auto full_size = static_cast<double>(fs::file_size(path));
  fs::remove(path);

  for (const double fraction : {0.0, 0.001, 0.01, 0.2, 0.5, 0.9, 0.99, 0.999, 0.9999}) {
    const auto limit = static_cast<rlim_t>(fraction * full_size);
    const ChildResult r = run_with_file_size_limit(limit, write);
    EXPECT_EQ(r.exit_code, 1) << "limit " << limit << ": " << r.message;
    if (fraction == 0.5) std::cout << "the message: " << r.message << "\n";
    EXPECT_NE(r.message.find("cannot write '" + path.string() + "'"), std::string::npos)
        << r.message;
    EXPECT_NE(r.message.find("file too large (EFBIG)"), std::string::npos) << r.message;
    EXPECT_EQ(files_in(folder), std::vector<std::string>{earlier.filename().string()})
        << "limit " << limit;
    EXPECT_EQ(test::read_bytes(earlier), earlier_bytes);
  }
  EXPECT_EQ(read_checkpoint(earlier).state.run_step, 100);
  EXPECT_EQ(list_checkpoints(folder), std::vector<fs::path>{earlier});
}

// A row of a CSV series (probes.csv, gas_residuals.csv) past the limit: WriteError naming the
// file and EFBIG in the words of the other writers; the rows before are whole, and the partial
// row that the refused write(2) may leave is dropped when the series is resumed. A resumed series
// refuses its next row the same way.
TEST(WriteFailures, CsvSeriesRowPastTheFileSizeLimit) {
  const fs::path folder = test::fresh_folder();
  const fs::path path = folder / "probes.csv";
  const std::string header = "time,bin_0,bin_1";
  const auto row = [](int k) {
    return fmt::format("{:.6e},{:.6e},{:.6e}", k * 1e-4, 1.0 * k, 2.0);
  };
  const ChildResult r = run_with_file_size_limit(10000, [&] {
    CsvSeries series(path, header);
    for (int k = 0; k < 100000; ++k) series.append(row(k));
  });
  EXPECT_EQ(r.exit_code, 1) << r.message;
  EXPECT_NE(
      r.message.find("cannot append a row to '" + path.string() + "': file too large (EFBIG)"),
      std::string::npos)
      << r.message;
  EXPECT_LE(fs::file_size(path), 10000u);

  const CsvSeries resumed = CsvSeries::resume(path, header, 1e9);
  const std::string text = test::read_bytes(path);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const auto rows = static_cast<int>(std::count(text.begin(), text.end(), '\n')) - 1;
  EXPECT_GT(rows, 100);
  std::string expected = header + "\n";
  for (int k = 0; k < rows; ++k) expected += row(k) + "\n";
  EXPECT_EQ(text, expected);

  const ChildResult again = run_with_file_size_limit(fs::file_size(path), [&] {
    CsvSeries series = CsvSeries::resume(path, header, 1e9);
    series.append(row(rows));
  });
  EXPECT_EQ(again.exit_code, 1) << again.message;
  EXPECT_NE(again.message.find("'" + path.string() + "': file too large (EFBIG)"),
            std::string::npos)
      << again.message;
  EXPECT_EQ(test::read_bytes(path), expected);
}

}  // namespace
}  // namespace ember::io
