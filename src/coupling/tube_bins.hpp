// The tube's surface in angular bins (Eqs. 34-35 and DESIGN.md's convention): the angle is
// measured from the top of the tube, 0 at the top, 180 degrees at the bottom, going round
// clockwise (towards +x first); 24 bins of 15 degrees centred at 7.5, 22.5, ... degrees.
// Gas-side quantities bin by the tube's mesh faces, particle-side ones by the DEM wall features
// (segments by their midpoint, vertices by their position).
#pragma once

#include <string>
#include <vector>

#include "dem/walls.hpp"
#include "mesh/mesh.hpp"

namespace ember::coupling {

class TubeBins {
 public:
  // The tube is the mesh patch `patch`, with centre `centre`; `depth` is the 2D slab depth d_p
  // (the tube's area per bin is its arc length times depth).
  TubeBins(const mesh::Mesh& mesh, const std::string& patch, const Vec2& centre, double depth,
           int bins = 24);

  // Angle from the top, clockwise, in [0, 360) degrees.
  [[nodiscard]] double angle_of(const Vec2& p) const;
  [[nodiscard]] int bin_of(const Vec2& p) const { return bin_of_angle(angle_of(p)); }
  // The bin holding an angle in [0, 360) degrees (a probe's).
  [[nodiscard]] int bin_of_angle(double degrees) const;
  [[nodiscard]] int bins() const { return bins_; }
  [[nodiscard]] double bin_centre(int b) const { return (b + 0.5) * 360.0 / bins_; }
  // Tube surface per bin [m^2]: the faces' lengths times the depth.
  [[nodiscard]] const std::vector<double>& area() const { return area_; }

  // Particle-tube coefficient per bin (Eq. 35 with the conduction of Eqs. 16-17): the heat the
  // tube's wall features gave the particles, over area and (T_wall - T_bed). `tube_wall` is the
  // tube's index in `walls`.
  [[nodiscard]] std::vector<double> particle_tube_h(const dem::WallSet& walls, unsigned tube_wall,
                                                    const std::vector<double>& feature_heat_rate,
                                                    double wall_temperature,
                                                    double bed_temperature) const;
  // Gas-tube coefficient per bin (Eq. 34): the heat the tube's faces gave the gas (the energy
  // equation's wall_heat_flux(), W per m depth, one value per boundary face), over the bin's
  // tube length and (T_wall - T_bed).
  [[nodiscard]] std::vector<double> gas_tube_h(const std::vector<double>& wall_heat_flux,
                                               double wall_temperature,
                                               double bed_temperature) const;
  // Local solids fraction per bin: the mean of 1 - alpha_f over the cells that touch the tube,
  // weighted by the length of their tube face.
  [[nodiscard]] std::vector<double> solids_fraction(const std::vector<double>& void_fraction) const;

 private:
  const mesh::Mesh& mesh_;
  Vec2 centre_;
  double depth_;
  int bins_;
  int first_face_ = 0, face_count_ = 0;
  std::vector<int> face_bin_;
  std::vector<double> area_;
};

// T_bed of Eqs. 34-35 (docs/coupling.md): the mean gas temperature of the bed, weighted by
// the gas volume alpha V of each cell, over the cells whose solids fraction 1 - alpha is at
// least `solids_threshold`; all cells when none is.
[[nodiscard]] double bed_gas_temperature(const mesh::Mesh& mesh,
                                         const std::vector<double>& void_fraction,
                                         const std::vector<double>& gas_temperature,
                                         double solids_threshold = 0.05);

}  // namespace ember::coupling
