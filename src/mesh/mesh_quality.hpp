// Mesh quality figures (as OpenFOAM's checkMesh reports them), per cell and in summary:
// - non-orthogonality of a face: the angle between its normal and the line joining the centres
//   it separates (boundary faces: owner centre to face centre); 0 on an orthogonal mesh;
// - skewness of a face: the distance from the face centre to where the centre-to-centre line
//   crosses the face, over the length of that line (0 when the line passes through the centre);
// - aspect ratio of a cell: its longest edge over its shortest.
#pragma once

#include <vector>

#include "mesh/mesh.hpp"

namespace ember::mesh {

struct MeshQuality {
  std::vector<double> cell_non_orthogonality;  // the worst of the cell's faces [degrees]
  std::vector<double> cell_skewness;           // the worst of the cell's internal faces
  std::vector<double> cell_aspect_ratio;
  double max_non_orthogonality = 0, mean_non_orthogonality = 0;  // over internal faces [deg]
  double max_skewness = 0;
  double max_aspect_ratio = 0;
  int triangles = 0, quadrilaterals = 0, other_cells = 0;
};

MeshQuality mesh_quality(const Mesh& mesh);

}  // namespace ember::mesh
