// Unit square of unstructured Frontal-Delaunay triangles (test_cfd_verification: heat
// conduction, convection-scheme order). Patches bottom, right, top, left.
DefineConstant[ cell_size = {0.05, Name "Parameters/cell_size"} ];
Point(1) = {0, 0, 0, cell_size};
Point(2) = {1, 0, 0, cell_size};
Point(3) = {1, 1, 0, cell_size};
Point(4) = {0, 1, 0, cell_size};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Mesh.Algorithm = 6;
Physical Curve("bottom") = {1};
Physical Curve("right") = {2};
Physical Curve("top") = {3};
Physical Curve("left") = {4};
Physical Surface("gas") = {1};
