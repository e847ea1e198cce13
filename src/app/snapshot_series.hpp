// Snapshots on the case's schedule (every `interval` of simulated time), each written by a
// callback to <folder>/<stem>/<stem>_<number>.<extension> and listed in <folder>/<stem>.pvd once
// complete. Used for the particles (.vtp) and the gas fields (.vtu).
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include "io/pvd_series.hpp"

namespace ember::app {

// The next due time of a series sampled every `interval`, after a sample at `time` taken because
// a due time lay within half a `step` of it: the multiple of `interval` after that one. It is
// measured from time + step / 2, not from `time` alone: the simulated clock, a sum of many
// steps, drifts below the multiples by more than any fixed epsilon (1e-10 s after 10^6 DEM
// steps), and a due time measured from `time` was then the one just sampled, so every sample was
// taken twice, one step apart (sessions 1-11: after some 2 s of Case 1's probes, 5 s of its
// snapshots).
inline double next_due_time(double time, double step, double interval) {
  return (std::floor((time + 0.5 * step) / interval) + 1) * interval;
}

class SnapshotSeries {
 public:
  using Writer = std::function<void(const std::filesystem::path& file, double time)>;

  SnapshotSeries(const std::filesystem::path& folder, std::string stem, std::string extension,
                 double interval, Writer writer)
      : folder_(folder),
        stem_(std::move(stem)),
        extension_(std::move(extension)),
        interval_(interval),
        writer_(std::move(writer)),
        series_(folder / (stem_ + ".pvd")) {
    if (interval_ > 0) std::filesystem::create_directories(folder / stem_);
  }
  // Goes on with an earlier run's series: entries after `time` (written after the checkpoint)
  // are dropped, the next file number and due time are the checkpoint's.
  void resume(double time, int count, double next) {
    series_ = io::PvdSeries::resume(folder_ / (stem_ + ".pvd"));
    series_.drop_after(time);
    count_ = count;
    next_ = next;
  }

  // Writes a snapshot if one is due at `time` (within half of `step`).
  void maybe_write(double time, double step) {
    if (interval_ <= 0 || time + 0.5 * step < next_) return;
    write(time);
    next_ = next_due_time(time, step, interval_);
  }
  void write(double time) {
    const std::filesystem::path rel =
        std::filesystem::path(stem_) / fmt::format("{}_{:06d}.{}", stem_, count_++, extension_);
    writer_(folder_ / rel, time);
    series_.add(time, rel);
  }
  [[nodiscard]] int count() const { return count_; }
  [[nodiscard]] double next() const { return next_; }
  [[nodiscard]] bool enabled() const { return interval_ > 0; }

 private:
  std::filesystem::path folder_;
  std::string stem_, extension_;
  double interval_;
  Writer writer_;
  double next_ = 0;
  int count_ = 0;
  io::PvdSeries series_;
};

}  // namespace ember::app
