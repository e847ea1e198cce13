// A CSV time series that grows by one row at a time (probes.csv): each row is written with its
// newline and flushed, so a run stopped at any moment leaves whole rows and at most one partial
// last line, which resume() drops together with the rows after the checkpoint's time.
#pragma once

#include <filesystem>
#include <fstream>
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

  // Appends one row (without its newline) and flushes it.
  void append(const std::string& row);
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  explicit CsvSeries(const std::filesystem::path& path);
  std::filesystem::path path_;
  std::ofstream out_;
};

}  // namespace ember::io
