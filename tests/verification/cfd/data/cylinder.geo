// Circular cylinder of diameter 1 in cross-flow (test_cfd_verification: heated cylinder at Re 20
// and 40). Domain [-upstream, downstream] x [-half_width, half_width], cylinder at the origin;
// Frontal-Delaunay triangles, cell size wall_size on the cylinder growing linearly with the
// distance to far_size. Patches inlet (x = -upstream), outlet (x = downstream), sides (y =
// +-half_width, slip), cylinder.
DefineConstant[
  upstream = {15, Name "Parameters/upstream"},
  downstream = {30, Name "Parameters/downstream"},
  half_width = {15, Name "Parameters/half_width"},
  wall_size = {0.03, Name "Parameters/wall_size"},
  far_size = {1.5, Name "Parameters/far_size"},
  growth = {0.12, Name "Parameters/growth"}
];
r = 0.5;
Point(1) = {-upstream, -half_width, 0, far_size};
Point(2) = {downstream, -half_width, 0, far_size};
Point(3) = {downstream, half_width, 0, far_size};
Point(4) = {-upstream, half_width, 0, far_size};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Point(5) = {0, 0, 0, wall_size};
Point(6) = {r, 0, 0, wall_size};
Point(7) = {0, r, 0, wall_size};
Point(8) = {-r, 0, 0, wall_size};
Point(9) = {0, -r, 0, wall_size};
Circle(5) = {6, 5, 7};
Circle(6) = {7, 5, 8};
Circle(7) = {8, 5, 9};
Circle(8) = {9, 5, 6};
Curve Loop(1) = {1, 2, 3, 4};
Curve Loop(2) = {5, 6, 7, 8};
Plane Surface(1) = {1, 2};
// Size = wall_size + growth * distance from the cylinder, capped at far_size; the wake behind
// the cylinder (the Re 40 recirculation is 2.2 D long) gets the same growth from the centre line.
Field[1] = Distance;
Field[1].CurvesList = {5, 6, 7, 8};
Field[1].NumPointsPerCurve = 200;
Field[2] = MathEval;
Field[2].F = Sprintf("Min(%g + %g * F1, %g)", wall_size, growth, far_size);
Background Field = 2;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;
Mesh.Algorithm = 6;
Physical Curve("inlet") = {4};
Physical Curve("outlet") = {2};
Physical Curve("sides") = {1, 3};
Physical Curve("cylinder") = {5, 6, 7, 8};
Physical Surface("gas") = {1};
