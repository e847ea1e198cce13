#include "io/csv_series.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace ember::io {

CsvSeries::CsvSeries(const std::filesystem::path& path) : path_(path) {}

CsvSeries::CsvSeries(const std::filesystem::path& path, const std::string& header) : path_(path) {
  write_file_atomically(path, [&](std::ostream& o) { o << header << '\n'; });
  out_.open(path, std::ios::app);
  if (!out_) throw Error(fmt::format("cannot open '{}' to append rows", path.string()));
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
  s.out_.open(path, std::ios::app);
  if (!s.out_) throw Error(fmt::format("cannot open '{}' to append rows", path.string()));
  return s;
}

void CsvSeries::append(const std::string& row) {
  out_ << row << '\n';
  out_.flush();
  if (!out_) throw RunError(fmt::format("cannot write to '{}' (disk full?)", path_.string()));
}

}  // namespace ember::io
