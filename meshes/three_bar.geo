// Three-bar mechanism of doc/three_bar.md (units: mm).
// Three straight bars with square a x a cross-sections, z in [-a/2, a/2], each
// centred on its link line; the end faces are flat, perpendicular to the link
// line and pass through the joint points (bar length = joint-to-joint distance).
//   P: A -> B,  Q: B -> C,  L: D -> C   (local axial coordinate from first to second point)
// Every bar is its own disconnected structured mesh of linear hexahedra; the bars
// overlap near the joints and share no nodes.
// Override parameters with e.g. gmsh -3 -setnumber n_along 16 -setnumber n_across 2 three_bar.geo
//
// Physical groups (tags are used by the program):
//   Volumes : "P" 1, "Q" 2, "L" 3
//   Surfaces: "P_A" 1, "P_B" 2, "Q_B" 3, "Q_C" 4, "L_D" 5, "L_C" 6 (end faces)

// Required: without it the built-in kernel merges coincident entities of
// different bars; each bar must stay a separate mesh.
Geometry.AutoCoherence = 0;
Mesh.MshFileVersion = 4.1;
Mesh.Binary = 0;

// DefineConstant (not "x = DefineNumber[...]"): only DefineConstant keeps a value
// given on the command line with -setnumber (checked with gmsh 4.8.4).
DefineConstant[
  a        = {10, Name "Parameters/a"},        // cross-section side
  n_along  = {32, Name "Parameters/n_along"},  // elements along every bar
  n_across = {1,  Name "Parameters/n_across"}  // elements across (in-plane and z)
];

// Joint points (z = 0).
xA = 0;            yA = 0;
xD = 250;          yD = 0;
xB = 0;            yB = 400;
xC = 475.04675423; yC = 468.77922139;

// Macro MakeBar: builds one bar from (bx0, by0) to (bx1, by1).
// Outputs: bar_vol (volume tag), bar_s0 / bar_s1 (end faces at the first /
// second point), bar_len (length).
Macro MakeBar
  bdx = bx1 - bx0;  bdy = by1 - by0;
  bar_len = Sqrt(bdx^2 + bdy^2);
  bex = bdx / bar_len;  bey = bdy / bar_len;  // axial unit vector e
  bnx = -bey;           bny = bex;            // in-plane normal n = z x e
  bh = a / 2;

  // Corners: p0..p3 at the first end, p4..p7 at the second end, in the (n, z)
  // pattern (-,-), (+,-), (+,+), (-,+).
  bp = newp;
  Point(bp + 0) = {bx0 - bh*bnx, by0 - bh*bny, -bh};
  Point(bp + 1) = {bx0 + bh*bnx, by0 + bh*bny, -bh};
  Point(bp + 2) = {bx0 + bh*bnx, by0 + bh*bny,  bh};
  Point(bp + 3) = {bx0 - bh*bnx, by0 - bh*bny,  bh};
  Point(bp + 4) = {bx1 - bh*bnx, by1 - bh*bny, -bh};
  Point(bp + 5) = {bx1 + bh*bnx, by1 + bh*bny, -bh};
  Point(bp + 6) = {bx1 + bh*bnx, by1 + bh*bny,  bh};
  Point(bp + 7) = {bx1 - bh*bnx, by1 - bh*bny,  bh};

  // Cross-section edges at the first end (bl+0..3) and second end (bl+4..7),
  // axial edges (bl+8..11).
  bl = newl;
  Line(bl + 0)  = {bp + 0, bp + 1};
  Line(bl + 1)  = {bp + 1, bp + 2};
  Line(bl + 2)  = {bp + 2, bp + 3};
  Line(bl + 3)  = {bp + 3, bp + 0};
  Line(bl + 4)  = {bp + 4, bp + 5};
  Line(bl + 5)  = {bp + 5, bp + 6};
  Line(bl + 6)  = {bp + 6, bp + 7};
  Line(bl + 7)  = {bp + 7, bp + 4};
  Line(bl + 8)  = {bp + 0, bp + 4};
  Line(bl + 9)  = {bp + 1, bp + 5};
  Line(bl + 10) = {bp + 2, bp + 6};
  Line(bl + 11) = {bp + 3, bp + 7};

  // Faces with outward normals.
  bc = newll; Curve Loop(bc) = {-(bl+3), -(bl+2), -(bl+1), -(bl+0)};
  bs0 = news; Plane Surface(bs0) = {bc};                       // first end, normal -e
  bc = newll; Curve Loop(bc) = {bl+4, bl+5, bl+6, bl+7};
  bs1 = news; Plane Surface(bs1) = {bc};                       // second end, normal +e
  bc = newll; Curve Loop(bc) = {bl+0, bl+9, -(bl+4), -(bl+8)};
  bs2 = news; Plane Surface(bs2) = {bc};                       // z = -a/2
  bc = newll; Curve Loop(bc) = {bl+1, bl+10, -(bl+5), -(bl+9)};
  bs3 = news; Plane Surface(bs3) = {bc};                       // +n side
  bc = newll; Curve Loop(bc) = {bl+2, bl+11, -(bl+6), -(bl+10)};
  bs4 = news; Plane Surface(bs4) = {bc};                       // z = +a/2
  bc = newll; Curve Loop(bc) = {bl+3, bl+8, -(bl+7), -(bl+11)};
  bs5 = news; Plane Surface(bs5) = {bc};                       // -n side

  bsl = newsl; Surface Loop(bsl) = {bs0, bs1, bs2, bs3, bs4, bs5};
  bar_vol = newv; Volume(bar_vol) = {bsl};

  // Structured hexahedral mesh: all curves, faces and the volume transfinite,
  // faces recombined into quads.
  Transfinite Curve {bl+0, bl+1, bl+2, bl+3, bl+4, bl+5, bl+6, bl+7} = n_across + 1;
  Transfinite Curve {bl+8, bl+9, bl+10, bl+11} = n_along + 1;
  Transfinite Surface {bs0, bs1, bs2, bs3, bs4, bs5};
  Recombine Surface {bs0, bs1, bs2, bs3, bs4, bs5};
  Transfinite Volume {bar_vol};

  bar_s0 = bs0;  bar_s1 = bs1;
Return

// Bar P: A -> B
bx0 = xA; by0 = yA; bx1 = xB; by1 = yB;
Call MakeBar;
vP = bar_vol; sPA = bar_s0; sPB = bar_s1;
Printf("bar P length = %.10g", bar_len);

// Bar Q: B -> C
bx0 = xB; by0 = yB; bx1 = xC; by1 = yC;
Call MakeBar;
vQ = bar_vol; sQB = bar_s0; sQC = bar_s1;
Printf("bar Q length = %.10g", bar_len);

// Bar L: D -> C
bx0 = xD; by0 = yD; bx1 = xC; by1 = yC;
Call MakeBar;
vL = bar_vol; sLD = bar_s0; sLC = bar_s1;
Printf("bar L length = %.10g", bar_len);

Physical Volume("P", 1) = {vP};
Physical Volume("Q", 2) = {vQ};
Physical Volume("L", 3) = {vL};

Physical Surface("P_A", 1) = {sPA};
Physical Surface("P_B", 2) = {sPB};
Physical Surface("Q_B", 3) = {sQB};
Physical Surface("Q_C", 4) = {sQC};
Physical Surface("L_D", 5) = {sLD};
Physical Surface("L_C", 6) = {sLC};
