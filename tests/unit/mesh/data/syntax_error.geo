// A .geo with a syntax error on line 3 (test_mesh: Gmsh's message must reach the user).
Point(1) = {0, 0, 0, 0.1};
Line(1) = {1,
