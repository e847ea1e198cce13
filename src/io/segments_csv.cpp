#include "io/segments_csv.hpp"

#include <fmt/format.h>

#include <ostream>
#include <string_view>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace ember::io {
namespace {

std::string csv_field(std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(s);
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

}  // namespace

void write_segments_csv(const std::filesystem::path& path,
                        const std::vector<std::array<Vec2, 2>>& segments,
                        const std::vector<std::string>& wall_name_per_segment) {
  if (segments.size() != wall_name_per_segment.size()) {
    throw Error(fmt::format("{}: {} wall segments but {} wall names", path.string(),
                            segments.size(), wall_name_per_segment.size()));
  }
  write_file_atomically(path, [&](std::ostream& out) {
    out << "x0,y0,x1,y1,wall\n";
    // {} prints the shortest text that reads back as the same double.
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const auto& [a, b] = segments[i];
      out << fmt::format("{},{},{},{},{}\n", a[0], a[1], b[0], b[1],
                         csv_field(wall_name_per_segment[i]));
    }
  });
}

}  // namespace ember::io
