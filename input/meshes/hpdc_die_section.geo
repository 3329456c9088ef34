// Plan view (x, y; metres) of the high-pressure die-casting die: included by
// hpdc_die_2d.geo and hpdc_die_3d.geo, which set the resolution (nx/px per
// grid column, ny/py per grid row, nr/pr radial cells around the channels)
// before the Include.
//
// A structured grid of 9 x 7 quadrilateral blocks, each a transfinite,
// recombined surface (quadrilaterals only). The four blocks that hold a
// cooling channel are O-grids: four patches between the block's square and
// the channel circle. The cavity blocks (plate and gate) are meshed too (the
// 3D die extrudes them in its halves) but belong to no physical group of the
// 2D file.
//
//   y [mm]
//    85 +------------------------------------------------+
//       |                     H13 die                    |
//    55 |        (O)                          (O)        |  channels r = 4 mm
//    40 |     +--------------------------------------+   |
//       |     |         plate cavity 100 x 40        |   |
//     0 |     +-----------------+------+-------------+   |
//   -15 |        (O)            | gate |       (O)       |
//   -45 +-----------------------+======+-----------------+  shot sleeve
//      -45    0     20        40    60      80   100   145   x [mm]
//
// Plate x = 0..100 mm, y = 0..40 mm; gate/runner x = 40..60 mm from the die
// face y = -45 mm (its opening there is the physical boundary "gate") up to
// the plate. Cooling channels of radius 4 mm centred at x = 20, 80 mm and
// y = -15, 55 mm: 15 mm from the plate faces, 20 mm from the gate.

xs[] = {-0.045, 0.000, 0.012, 0.028, 0.040, 0.060, 0.072, 0.088, 0.100, 0.145};
ys[] = {-0.045, -0.023, -0.007, 0.000, 0.040, 0.047, 0.063, 0.085};
NX = 10;
NY = 8;
R = 0.004; // channel radius

// block kind, row by row (j = 0 bottom ... 6 top), column i = 0..8:
// 0 die, 1 cavity, 3 die with a cooling channel
kind[] = {0, 0, 0, 0, 1, 0, 0, 0, 0,
          0, 0, 3, 0, 1, 0, 3, 0, 0,
          0, 0, 0, 0, 1, 0, 0, 0, 0,
          0, 1, 1, 1, 1, 1, 1, 1, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 3, 0, 0, 0, 3, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0};

For j In {0:NY - 1}
  For i In {0:NX - 1}
    p[j * NX + i] = newp;
    Point(p[j * NX + i]) = {xs[i], ys[j], 0};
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

// blocks; blk[] lists the surfaces, blkof[] the block each belongs to,
// blkpatch[] the O-grid patch (0 bottom, 1 right, 2 top, 3 left; -1 none)
blk[] = {};
blkof[] = {};
blkpatch[] = {};
chan[] = {};   // channel circle arcs
For j In {0:NY - 2}
  For i In {0:NX - 2}
    b = j * (NX - 1) + i;
    sb = hl[j * (NX - 1) + i];
    sr = vl[j * NX + i + 1];
    st = hl[(j + 1) * (NX - 1) + i];
    sl = vl[j * NX + i];
    If (kind[b] != 3)
      cl = newll;
      Curve Loop(cl) = {sb, sr, -st, -sl};
      s = news;
      Plane Surface(s) = {cl};
      Transfinite Surface{s};
      Recombine Surface{s};
      blk[] += s;
      blkof[] += b;
      blkpatch[] += -1;
    EndIf
    If (kind[b] == 3)
      // O-grid around the channel at the block centre
      xc = 0.5 * (xs[i] + xs[i + 1]);
      yc = 0.5 * (ys[j] + ys[j + 1]);
      c = newp;
      Point(c) = {xc, yc, 0};
      d = R * Sqrt(0.5);
      q0 = newp; Point(q0) = {xc - d, yc - d, 0};
      q1 = newp; Point(q1) = {xc + d, yc - d, 0};
      q2 = newp; Point(q2) = {xc + d, yc + d, 0};
      q3 = newp; Point(q3) = {xc - d, yc + d, 0};
      // arcs counter-clockwise q0 -> q1 -> q2 -> q3 -> q0 (bottom, right, top, left)
      a0 = newl; Circle(a0) = {q0, c, q1};
      a1 = newl; Circle(a1) = {q1, c, q2};
      a2 = newl; Circle(a2) = {q2, c, q3};
      a3 = newl; Circle(a3) = {q3, c, q0};
      Transfinite Curve{a0} = nx[i] + 1;
      Transfinite Curve{a2} = nx[i] + 1;
      Transfinite Curve{a1} = ny[j] + 1;
      Transfinite Curve{a3} = ny[j] + 1;
      chan[] += {a0, a1, a2, a3};
      // radial lines from the block corners to the circle (cells shrink towards it)
      r0 = newl; Line(r0) = {p[j * NX + i], q0};
      r1 = newl; Line(r1) = {p[j * NX + i + 1], q1};
      r2 = newl; Line(r2) = {p[(j + 1) * NX + i + 1], q2};
      r3 = newl; Line(r3) = {p[(j + 1) * NX + i], q3};
      Transfinite Curve{r0, r1, r2, r3} = nr + 1 Using Progression pr;
      loops[] = {};
      cl = newll; Curve Loop(cl) = {sb, r1, -a0, -r0}; loops[] += cl;
      cl = newll; Curve Loop(cl) = {sr, r2, -a1, -r1}; loops[] += cl;
      cl = newll; Curve Loop(cl) = {-st, r3, -a2, -r2}; loops[] += cl;
      cl = newll; Curve Loop(cl) = {-sl, r0, -a3, -r3}; loops[] += cl;
      For m In {0:3}
        s = news;
        Plane Surface(s) = {loops[m]};
        Transfinite Surface{s};
        Recombine Surface{s};
        blk[] += s;
        blkof[] += b;
        blkpatch[] += m;
      EndFor
    EndIf
  EndFor
EndFor

// classify the grid lines: role 0 interior, 1 cavity wall, 2 gate (cavity
// against the outside), 3 outer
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
