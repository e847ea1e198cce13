// `ember mesh CASE.yaml`: the case's mesh, its size and quality, and a .vtu to look at.
#pragma once

#include <filesystem>
#include <iosfwd>

namespace ember::app {

// Prints the report to `out`, writes the mesh with its quality fields to `vtu`; returns 0.
int mesh_report(const std::filesystem::path& case_file, const std::filesystem::path& vtu,
                std::ostream& out);

}  // namespace ember::app
