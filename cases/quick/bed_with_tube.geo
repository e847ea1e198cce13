// Small fluidized bed with an immersed tube for the one-minute demo (cases/quick), in metres.
// Same layout and names as cases/paper/bed_with_tube.geo, scaled down about 2.5x in width.
// A 2D rectangle (x from 0 to bed_width, y from 0 to bed_height) with a circular hole for the tube.
// Boundary names are those the case files and the tube statistics use: inlet (distributor, y = 0),
// outlet (top), walls (the two sides), tube (the circle); the gas region is the surface "gas".
// Every value in DefineConstant can be overridden: from ember through load_mesh parameters (the
// case file's mesh parameters), from the command line with `gmsh -2 -setnumber tube_y 0.1 FILE`;
// see docs/mesh.md.
DefineConstant[
  bed_width = {0.060, Name "Parameters/bed_width"},
  bed_height = {0.200, Name "Parameters/bed_height"},
  tube_diameter = {0.012, Name "Parameters/tube_diameter"},
  // Low in the bed so that a shallow settled bed covers it.
  tube_y = {0.035, Name "Parameters/tube_y"},
  tube_x = {bed_width / 2, Name "Parameters/tube_x"},
  // Cell size far from the tube and on it.
  cell_size = {0.003, Name "Parameters/cell_size"},
  tube_cell_size = {0.001, Name "Parameters/tube_cell_size"}
];
// Size grows linearly away from the tube by this much per unit distance: 0.25 keeps neighbouring
// cells within ~25% of each other (FV practice: below 1.2-1.3).
size_growth = 0.25;

r = tube_diameter / 2;
If (tube_x - r <= 0 || tube_x + r >= bed_width || tube_y - r <= 0 || tube_y + r >= bed_height)
  Error("bed_with_tube.geo: the tube (x = %g, y = %g, diameter %g) must lie inside the bed (%g x %g)",
        tube_x, tube_y, tube_diameter, bed_width, bed_height);
EndIf

// Bed corners, counter-clockwise from the origin.
Point(1) = {0, 0, 0, cell_size};
Point(2) = {bed_width, 0, 0, cell_size};
Point(3) = {bed_width, bed_height, 0, cell_size};
Point(4) = {0, bed_height, 0, cell_size};
Line(1) = {1, 2};  // inlet
Line(2) = {2, 3};  // right wall
Line(3) = {3, 4};  // outlet
Line(4) = {4, 1};  // left wall

// Tube: centre and four quarter arcs, starting at the top (the 0 deg of the tube statistics).
Point(5) = {tube_x, tube_y, 0, tube_cell_size};
Point(6) = {tube_x, tube_y + r, 0, tube_cell_size};
Point(7) = {tube_x + r, tube_y, 0, tube_cell_size};
Point(8) = {tube_x, tube_y - r, 0, tube_cell_size};
Point(9) = {tube_x - r, tube_y, 0, tube_cell_size};
Circle(5) = {6, 5, 7};
Circle(6) = {7, 5, 8};
Circle(7) = {8, 5, 9};
Circle(8) = {9, 5, 6};

Curve Loop(1) = {1, 2, 3, 4};
Curve Loop(2) = {5, 6, 7, 8};
Plane Surface(1) = {1, 2};

Physical Curve("inlet") = {1};
Physical Curve("outlet") = {3};
Physical Curve("walls") = {2, 4};
Physical Curve("tube") = {5, 6, 7, 8};
Physical Surface("gas") = {1};

// Size field: tube_cell_size on the tube, growing linearly to cell_size.
Field[1] = Distance;
Field[1].CurvesList = {5, 6, 7, 8};
Field[1].NNodesByEdge = 200;
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = tube_cell_size;
Field[2].SizeMax = cell_size;
Field[2].DistMin = 0;
Field[2].DistMax = (cell_size - tube_cell_size) / size_growth;
Background Field = 2;

Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;
Mesh.Algorithm = 6;  // Frontal-Delaunay: well-shaped triangles
Mesh.ElementOrder = 1;
