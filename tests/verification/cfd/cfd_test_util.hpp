// Helpers of the cfd verification tests: meshes, error norms, fitted orders.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "mesh/gmsh_reader.hpp"
#include "mesh/mesh.hpp"

namespace ember::cfd::testing {

inline const std::filesystem::path data_dir =
    std::filesystem::path(EMBER_SOURCE_DIR) / "tests/verification/cfd/data";

inline mesh::Mesh load(const std::string& geo, const std::map<std::string, double>& parameters) {
  return mesh::load_mesh(data_dir / geo, parameters);
}

// Mean cell size sqrt(total area / cells), the h of the order fits.
inline double mean_cell_size(const mesh::Mesh& m) {
  double area = 0.0;
  for (double v : m.cell_volumes) area += v;
  return std::sqrt(area / m.n_cells());
}

// Slope of log(error) against log(h), least squares over all points: the observed order.
inline double fitted_order(const std::vector<double>& h, const std::vector<double>& error) {
  const std::size_t count = h.size();
  const double n = static_cast<double>(count);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double x = std::log(h[i]);
    const double y = std::log(error[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// A CSV file without its '#' comment lines, as rows of numbers (the header row is skipped).
inline std::vector<std::vector<double>> read_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<double>> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace ember::cfd::testing
