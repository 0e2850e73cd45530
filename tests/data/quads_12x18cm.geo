// An unstructured quadrangle mesh of a 12 cm x 18 cm rectangle (1 cm elements): Delaunay
// triangles recombined into quadrangles (Blossom). Irregular quadrangles for the
// thermal-expansion tests (tests/coupling/test_thermal_expansion.cpp). Made with
//   gmsh -2 quads_12x18cm.geo -o quads_12x18cm.msh -format msh41
lc = 0.01;
Point(1) = {0, 0, 0, lc};
Point(2) = {0.12, 0, 0, lc};
Point(3) = {0.12, 0.18, 0, lc};
Point(4) = {0, 0.18, 0, lc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Surface("rock") = {1};
Mesh.Algorithm = 5;
Mesh.RecombineAll = 1;
Mesh.RecombinationAlgorithm = 1;
