#include "io/csv_series.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace ember::io {

CsvSeries::CsvSeries(const std::filesystem::path& path) : path_(path) {}

CsvSeries::CsvSeries(const std::filesystem::path& path, const std::string& header) : path_(path) {
  write_file_atomically(path, [&](std::ostream& o) { o << header << '\n'; });
  open_for_appending();
}

CsvSeries::~CsvSeries() {
  if (fd_ >= 0) ::close(fd_);
}

CsvSeries::CsvSeries(CsvSeries&& other) noexcept
    : path_(std::move(other.path_)), fd_(std::exchange(other.fd_, -1)) {}

CsvSeries& CsvSeries::operator=(CsvSeries&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

void CsvSeries::open_for_appending() {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) {
    const int error = errno;
    throw WriteError(error, fmt::format("cannot open '{}' to append rows: {}", path_.string(),
                                        write_failure_cause(error)));
  }
}

CsvSeries CsvSeries::resume(const std::filesystem::path& path, const std::string& header,
                            double time) {
  if (!std::filesystem::exists(path)) return CsvSeries(path, header);
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  std::vector<std::string> kept;
  std::size_t begin = 0;
  bool first = true;
  while (begin < all.size()) {
    const std::size_t end = all.find('\n', begin);
    if (end == std::string::npos) break;  // a partial last line: the run stopped mid-row
    const std::string line = all.substr(begin, end - begin);
    begin = end + 1;
    if (first) {
      if (line != header) {
        throw InputError(fmt::format("{}: header '{}' is not the one this run writes ('{}')",
                                     path.string(), line, header));
      }
      first = false;
      continue;
    }
    char* stop = nullptr;
    const double t = std::strtod(line.c_str(), &stop);
    if (stop == line.c_str()) continue;
    if (t <= time + 1e-9 * std::max(1.0, std::abs(time))) kept.push_back(line);
  }
  write_file_atomically(path, [&](std::ostream& o) {
    o << header << '\n';
    for (const auto& l : kept) o << l << '\n';
  });
  CsvSeries s(path);
  s.open_for_appending();
  return s;
}

std::string CsvSeries::header_of(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line)) return {};
  return line;
}

void CsvSeries::append(const std::string& row) {
  const std::string line = row + '\n';
  if (const int error = write_fully(fd_, line); error != 0) {
    throw WriteError(error, fmt::format("cannot append a row to '{}': {}; the rows before it are "
                                        "kept (a partial last row is dropped on resume)",
                                        path_.string(), write_failure_cause(error)));
  }
}

}  // namespace ember::io
