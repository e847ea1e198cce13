// A CSV time series that grows by one row at a time (probes.csv, gas_residuals.csv): each row is
// written with its newline by one write(2) of its own (no stream buffer in between), so a run
// stopped at any moment leaves whole rows and at most one partial last line, which resume()
// drops together with the rows after the checkpoint's time.
//
// A row the operating system refuses (a full disk, a quota, a file size limit, a failing device)
// throws ember::WriteError naming the file and the cause in the words of the other writers
// (write_failure_cause, core/atomic_file.hpp).
#pragma once

#include <filesystem>
#include <string>

namespace ember::io {

class CsvSeries {
 public:
  // A new series: writes the header line (replacing an older file).
  CsvSeries(const std::filesystem::path& path, const std::string& header);
  // Goes on with the file of an earlier run: keeps the header and the whole rows whose first
  // column is at most `time` (with a relative tolerance of 1e-9), rewritten atomically; a new
  // series when the file does not exist. InputError when its header is another one.
  static CsvSeries resume(const std::filesystem::path& path, const std::string& header,
                          double time);
  // The first line of the file at `path` (without its newline), empty when there is none: which
  // layout an earlier run wrote, before resume().
  static std::string header_of(const std::filesystem::path& path);
  ~CsvSeries();
  CsvSeries(CsvSeries&& other) noexcept;
  CsvSeries& operator=(CsvSeries&& other) noexcept;
  CsvSeries(const CsvSeries&) = delete;
  CsvSeries& operator=(const CsvSeries&) = delete;

  // Appends one row (without its newline). WriteError when the system refuses it.
  void append(const std::string& row);
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  explicit CsvSeries(const std::filesystem::path& path);
  // Opens path_ for appending rows.
  void open_for_appending();
  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace ember::io
