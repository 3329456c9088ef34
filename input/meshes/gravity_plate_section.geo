// Cross-section (x horizontal, y up, metres) of the gravity-poured plate
// mould: included by gravity_plate_2d.geo and gravity_plate_3d.geo, which
// set the resolution (nx/px, ny/py) before the Include.
//
// The section is a structured grid of 6 x 5 quadrilateral blocks; every block
// is a transfinite, recombined surface, so the mesh is quadrilaterals only.
// The cavity blocks are meshed too (the 3D mould extrudes them below and
// above the cavity) but the 2D file puts them in no physical group, so they
// are not written.
//
//   y [mm]
//   100 +----+=cup=+-------------------------------------------+
//       |    \   /           sand                              |
//    80 |     |s |                                             |
//       |     |p |                                             |
//    60 |     |r |  +-----------------------------------+--+   |
//       |     |u |  |          plate cavity             |ch|   |
//    12 |     |e +--+       120 x 60                    |il|   |
//     0 |     +-runner-+------------------------------ -+--+   |
//       |                                                      |
//   -40 +------------------------------------------------------+
//      -40    0 12  40                                 160 180 200  x [mm]
//
// Pouring cup: 30 mm wide at the top (y = 100 mm), narrowing to the sprue
// (12 mm wide) at y = 80 mm. Sprue x = 0..12 mm, y = 0..80 mm. Runner
// x = 12..40 mm, y = 0..12 mm. Plate x = 40..160 mm, y = 0..60 mm. Copper end
// chill x = 160..180 mm, y = 0..60 mm against the far end of the plate.

xs[] = {-0.040, 0.000, 0.012, 0.040, 0.160, 0.180, 0.200};
ys[] = {-0.040, 0.000, 0.012, 0.060, 0.080, 0.100};
NX = 7; // grid lines in x
NY = 6; // grid lines in y

// block kind, row by row (j = 0 bottom ... 4 top), column i = 0..5:
// 0 sand, 1 cavity, 2 chill
kind[] = {0, 0, 0, 0, 0, 0,
          0, 1, 1, 1, 2, 0,
          0, 1, 0, 1, 2, 0,
          0, 1, 0, 0, 0, 0,
          0, 1, 0, 0, 0, 0};

// grid points; the two points at the top of the sprue column are moved out to
// make the pouring cup
For j In {0:NY - 1}
  For i In {0:NX - 1}
    x = xs[i];
    If (j == NY - 1 && i == 1)
      x = -0.009;
    EndIf
    If (j == NY - 1 && i == 2)
      x = 0.021;
    EndIf
    p[j * NX + i] = newp;
    Point(p[j * NX + i]) = {x, ys[j], 0};
  EndFor
EndFor

// horizontal lines hl(j, i): P(i, j) -> P(i + 1, j); vertical vl(j, i): P(i, j) -> P(i, j + 1)
For j In {0:NY - 1}
  For i In {0:NX - 2}
    hl[j * (NX - 1) + i] = newl;
    Line(hl[j * (NX - 1) + i]) = {p[j * NX + i], p[j * NX + i + 1]};
    Transfinite Curve{hl[j * (NX - 1) + i]} = nx[i] + 1 Using Progression px[i];
  EndFor
EndFor
For j In {0:NY - 2}
  For i In {0:NX - 1}
    vl[j * NX + i] = newl;
    Line(vl[j * NX + i]) = {p[j * NX + i], p[(j + 1) * NX + i]};
    Transfinite Curve{vl[j * NX + i]} = ny[j] + 1 Using Progression py[j];
  EndFor
EndFor

// blocks
For j In {0:NY - 2}
  For i In {0:NX - 2}
    cl = newll;
    Curve Loop(cl) = {hl[j * (NX - 1) + i], vl[j * NX + i + 1], -hl[(j + 1) * (NX - 1) + i], -vl[j * NX + i]};
    blk[j * (NX - 1) + i] = news;
    Plane Surface(blk[j * (NX - 1) + i]) = {cl};
    Transfinite Surface{blk[j * (NX - 1) + i]};
    Recombine Surface{blk[j * (NX - 1) + i]};
  EndFor
EndFor

// classify the block edges: role 0 interior, 1 cavity wall, 2 inlet, 3 outer
// kind of the blocks on the two sides of each line (-1 outside)
For j In {0:NY - 1}
  For i In {0:NX - 2}
    a = -1;
    b = -1;
    If (j > 0)
      a = kind[(j - 1) * (NX - 1) + i];
    EndIf
    If (j < NY - 1)
      b = kind[j * (NX - 1) + i];
    EndIf
    role = 0;
    If ((a == 1 && b != 1 && b != -1) || (b == 1 && a != 1 && a != -1))
      role = 1;
    EndIf
    If ((a == 1 && b == -1) || (b == 1 && a == -1))
      role = 2;
    EndIf
    If ((a == -1 && b != 1 && b != -1) || (b == -1 && a != 1 && a != -1))
      role = 3;
    EndIf
    hrole[j * (NX - 1) + i] = role;
  EndFor
EndFor
For j In {0:NY - 2}
  For i In {0:NX - 1}
    a = -1;
    b = -1;
    If (i > 0)
      a = kind[j * (NX - 1) + i - 1];
    EndIf
    If (i < NX - 1)
      b = kind[j * (NX - 1) + i];
    EndIf
    role = 0;
    If ((a == 1 && b != 1 && b != -1) || (b == 1 && a != 1 && a != -1))
      role = 1;
    EndIf
    If ((a == 1 && b == -1) || (b == 1 && a == -1))
      role = 2;
    EndIf
    If ((a == -1 && b != 1 && b != -1) || (b == -1 && a != 1 && a != -1))
      role = 3;
    EndIf
    vrole[j * NX + i] = role;
  EndFor
EndFor
