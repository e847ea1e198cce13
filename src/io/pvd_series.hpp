// A ParaView time series (.pvd): a list of (time, file) entries that ParaView opens as one
// animated data set. The whole .pvd is rewritten atomically after every entry, so a run stopped
// at any moment leaves a valid .pvd that lists only files that were completely written.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace ember::io {

class PvdSeries {
 public:
  struct Entry {
    double time = 0.0;  // [s]
    std::string file;   // relative to the .pvd's folder, '/'-separated
  };

  // An empty series that will be written to `pvd_path`; nothing is written until add().
  explicit PvdSeries(std::filesystem::path pvd_path);

  // A series that goes on from what `pvd_path` already lists (resumed runs); empty if the file
  // does not exist. Throws ember::InputError naming the file if it is not a .pvd we can read.
  [[nodiscard]] static PvdSeries resume(const std::filesystem::path& pvd_path);

  // Appends (time, file) and rewrites the .pvd. Write the data file first, then add() it.
  void add(double time, const std::filesystem::path& file_relative_to_pvd);

  // Drops the entries later than `time` (a run resumed from an earlier restart overwrites them)
  // and rewrites the .pvd if anything was dropped.
  void drop_after(double time);

  [[nodiscard]] const std::vector<Entry>& entries() const { return entries_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  void write() const;

  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

}  // namespace ember::io
