// Fluidized bed with an immersed tube: the reference paper's bed (Tables 1 and 2), in metres.
// A 2D rectangle (x from 0 to bed_width, y from 0 to bed_height) with a circular hole for the tube.
// Boundary names are those the case files and the tube statistics use: inlet (distributor, y = 0),
// outlet (top), walls (the two sides), tube (the circle); the gas region is the surface "gas".
// Every value in DefineConstant can be overridden: from ember through load_mesh parameters (the
// case file's mesh parameters), from the command line with `gmsh -2 -setnumber tube_y 0.1 FILE`;
// see docs/mesh.md.
DefineConstant[
  bed_width = {0.150, Name "Parameters/bed_width"},
  bed_height = {0.750, Name "Parameters/bed_height"},
  tube_diameter = {0.040, Name "Parameters/tube_diameter"},
  // The paper does not give the tube height; 80 mm buries it under ~15 mm of settled bed
  // (DESIGN.md, "The reference case").
  tube_y = {0.080, Name "Parameters/tube_y"},
  tube_x = {bed_width / 2, Name "Parameters/tube_x"},
  // Cell size far from the tube and on it: the far size is 4-12 particle diameters (d = 0.5 to
  // 1.5 mm), the usual range for the void fraction of Eq. 20 to be smooth.
  cell_size = {0.006, Name "Parameters/cell_size"},
  tube_cell_size = {0.0015, Name "Parameters/tube_cell_size"},
  // A layer of quadrangles on the tube (off at 0): tube_cell_size thick at the wall, each layer
  // tube_layer_ratio times the one below, up to tube_layer_thickness; its cells are
  // tube_face_size long along the tube (rounded to a multiple of 24 faces, so that every
  // 15-degree bin of the tube statistics holds whole faces). The gas's thermal layer needs thin
  // cells across the wall more than along it: the paper cases' quadrangles, 0.125 mm by 0.5 mm,
  // take 8,782 cells where 0.25 mm triangles took 12,710 (docs/results.md, "A lighter mesh").
  tube_layer_thickness = {0, Name "Parameters/tube_layer_thickness"},
  tube_layer_ratio = {1.2, Name "Parameters/tube_layer_ratio"},
  tube_face_size = {0.001, Name "Parameters/tube_face_size"},
  // Above freeboard_y the cells grow (at size_growth) to freeboard_cell_size: the gas above the
  // bed carries hardly any particles. Equal to cell_size (the default), the mesh is uniform.
  freeboard_y = {0.3, Name "Parameters/freeboard_y"},
  freeboard_cell_size = {0.006, Name "Parameters/freeboard_cell_size"}
];
// Size grows linearly away from the tube by this much per unit distance: 0.25 keeps neighbouring
// cells within ~25% of each other (FV practice: below 1.2-1.3) and the mesh near 7,800 cells.
size_growth = 0.25;

r = tube_diameter / 2;
If (tube_layer_thickness < 0 || tube_layer_ratio < 1 || tube_face_size <= 0 || freeboard_cell_size <= 0)
  Error("bed_with_tube.geo: tube_layer_thickness %g must be >= 0, tube_layer_ratio %g >= 1, tube_face_size %g and freeboard_cell_size %g > 0",
        tube_layer_thickness, tube_layer_ratio, tube_face_size, freeboard_cell_size);
EndIf
// The size of the mesh on the tube: along the wall.
surface_size = tube_layer_thickness > 0 ? tube_face_size : tube_cell_size;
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

// Size field: surface_size on the tube (beyond its layer of quadrangles, if any), growing
// linearly to cell_size, and to freeboard_cell_size above freeboard_y.
far_size = Max(cell_size, freeboard_cell_size);
Field[1] = Distance;
Field[1].CurvesList = {5, 6, 7, 8};
Field[1].NNodesByEdge = 200;
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = surface_size;
Field[2].SizeMax = far_size;
Field[2].DistMin = tube_layer_thickness;
Field[2].DistMax = tube_layer_thickness + (far_size - surface_size) / size_growth;
Field[3] = MathEval;
Field[3].F = Sprintf("Min(%g, %g + %g * Max(0, y - %g))", freeboard_cell_size, cell_size,
                     size_growth, freeboard_y);
Field[4] = Min;
Field[4].FieldsList = {2, 3};
Background Field = 4;

If (tube_layer_thickness > 0)
  // Whole faces per bin: 24 bins, each quarter circle a quarter of the faces.
  tube_faces = 24 * Max(1, Round(Pi * tube_diameter / (24 * tube_face_size)));
  Transfinite Curve {5, 6, 7, 8} = tube_faces / 4 + 1;
  Field[5] = BoundaryLayer;
  Field[5].CurvesList = {5, 6, 7, 8};
  Field[5].Size = tube_cell_size;
  Field[5].Ratio = tube_layer_ratio;
  Field[5].Thickness = tube_layer_thickness;
  Field[5].Quads = 1;
  BoundaryLayer Field = 5;
EndIf

Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;
Mesh.Algorithm = 6;  // Frontal-Delaunay: well-shaped triangles
Mesh.ElementOrder = 1;
