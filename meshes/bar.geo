// Straight prismatic bar for tests: x in [0,L], y in [-a/2,a/2], z in [-b/2,b/2].
// Structured mesh of linear hexahedra only (transfinite + recombine).
// Override parameters with e.g. gmsh -3 -setnumber L 400 -setnumber n_along 16 bar.geo
//
// Physical groups (tags are used by the program):
//   Volume  "BAR"       1
//   Surface "BAR_LEFT"  1  (face x = 0)
//   Surface "BAR_RIGHT" 2  (face x = L)

Geometry.AutoCoherence = 0;
Mesh.MshFileVersion = 4.1;
Mesh.Binary = 0;

// DefineConstant (not "x = DefineNumber[...]"): only DefineConstant keeps a value
// given on the command line with -setnumber (checked with gmsh 4.8.4; the
// DefineNumber form silently ignores -setnumber). Both are ONELAB parameters.
DefineConstant[
  L        = {400, Name "Parameters/L"},        // length along x
  a        = {10,  Name "Parameters/a"},        // width in y
  b        = {10,  Name "Parameters/b"},        // height in z
  n_along  = {16,  Name "Parameters/n_along"},  // elements along x
  n_across = {1,   Name "Parameters/n_across"}  // elements across (y and z)
];

// Corner points: 1-4 on x = 0, 5-8 on x = L (same (y,z) pattern).
Point(1) = {0, -a/2, -b/2};
Point(2) = {0,  a/2, -b/2};
Point(3) = {0,  a/2,  b/2};
Point(4) = {0, -a/2,  b/2};
Point(5) = {L, -a/2, -b/2};
Point(6) = {L,  a/2, -b/2};
Point(7) = {L,  a/2,  b/2};
Point(8) = {L, -a/2,  b/2};

// Cross-section edges at x = 0 (1-4) and x = L (5-8), axial edges (9-12).
Line(1)  = {1, 2};
Line(2)  = {2, 3};
Line(3)  = {3, 4};
Line(4)  = {4, 1};
Line(5)  = {5, 6};
Line(6)  = {6, 7};
Line(7)  = {7, 8};
Line(8)  = {8, 5};
Line(9)  = {1, 5};
Line(10) = {2, 6};
Line(11) = {3, 7};
Line(12) = {4, 8};

// Faces, oriented with outward normals.
Curve Loop(1) = {-4, -3, -2, -1};  Plane Surface(1) = {1};  // x = 0
Curve Loop(2) = {5, 6, 7, 8};      Plane Surface(2) = {2};  // x = L
Curve Loop(3) = {1, 10, -5, -9};   Plane Surface(3) = {3};  // z = -b/2
Curve Loop(4) = {2, 11, -6, -10};  Plane Surface(4) = {4};  // y = +a/2
Curve Loop(5) = {3, 12, -7, -11};  Plane Surface(5) = {5};  // z = +b/2
Curve Loop(6) = {4, 9, -8, -12};   Plane Surface(6) = {6};  // y = -a/2

Surface Loop(1) = {1, 2, 3, 4, 5, 6};
Volume(1) = {1};

// Structured mesh: every curve transfinite (n+1 nodes), every face transfinite
// and recombined into quads, the volume transfinite -> hexahedra only.
Transfinite Curve {1:8}  = n_across + 1;
Transfinite Curve {9:12} = n_along + 1;
Transfinite Surface {1:6};
Recombine Surface {1:6};
Transfinite Volume {1};

Physical Volume("BAR", 1) = {1};
Physical Surface("BAR_LEFT", 1)  = {1};
Physical Surface("BAR_RIGHT", 2) = {2};
