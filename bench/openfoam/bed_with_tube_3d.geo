// The paper's bed-with-tube mesh as OpenFOAM wants it (bench/openfoam_cfd.sh): the 2D mesh of
// cases/paper/bed_with_tube.geo, unchanged, extruded by one layer of prisms in z. gmshToFoam
// needs a 3D mesh; the front and back faces become `empty` patches, so the OpenFOAM run is 2D on
// exactly ember's cells. Run from this folder's copy (the script copies both .geo files).
Include "bed_with_tube.geo";

depth = 0.01;  // z thickness [m]; any value gives the same 2D solution

// The included file's physical curves would export line elements; only the extruded surfaces
// and the volume are wanted.
Delete Physicals;

// Extrude the meshed surface: out[0] the front (z = depth), out[1] the volume, then one lateral
// surface per boundary curve of Surface 1, in the order of its curve loops: lines 1-4 (inlet,
// right wall, outlet, left wall), then the tube arcs 5-8.
out[] = Extrude {0, 0, depth} { Surface{1}; Layers{1}; Recombine; };

Physical Surface("inlet") = {out[2]};
Physical Surface("walls") = {out[3], out[5]};
Physical Surface("outlet") = {out[4]};
Physical Surface("tube") = {out[6], out[7], out[8], out[9]};
Physical Surface("front") = {out[0]};
Physical Surface("back") = {1};
Physical Volume("gas") = {out[1]};

Mesh.MshFileVersion = 2.2;  // the format gmshToFoam of OpenFOAM v1912 reads
