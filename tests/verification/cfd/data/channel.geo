// Plane channel, length x height, unstructured Frontal-Delaunay triangles (test_cfd_verification:
// Poiseuille flow, porous flow). Patches inlet (x = 0), outlet (x = length), walls (y = 0, H).
DefineConstant[
  length = {0.4, Name "Parameters/length"},
  height = {0.1, Name "Parameters/height"},
  cell_size = {0.01, Name "Parameters/cell_size"}
];
Point(1) = {0, 0, 0, cell_size};
Point(2) = {length, 0, 0, cell_size};
Point(3) = {length, height, 0, cell_size};
Point(4) = {0, height, 0, cell_size};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Mesh.Algorithm = 6;
Physical Curve("inlet") = {4};
Physical Curve("outlet") = {2};
Physical Curve("walls") = {1, 3};
Physical Surface("gas") = {1};
