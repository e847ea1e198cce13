// Wall segments as CSV, for pictures of the bed (tools/plot_bed.py) and for checking geometry.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/vec.hpp"

namespace ember::io {

// Writes one row per segment, columns x0,y0,x1,y1,wall (end points [m] and the wall's name),
// atomically. Names holding a comma, quote or line break are quoted as RFC 4180 says.
// Throws ember::Error if the two vectors differ in length or the file cannot be written.
void write_segments_csv(const std::filesystem::path& path,
                        const std::vector<std::array<Vec2, 2>>& segments,
                        const std::vector<std::string>& wall_name_per_segment);

}  // namespace ember::io
