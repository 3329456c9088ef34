// Gravity-poured plate, 3D: the section of gravity_plate_section.geo (x, y;
// y up, metres) extruded through the thickness z in three slabs:
//   z = -0.040 .. 0     sand (full section)
//   z =  0     .. 0.020 the cavity slab: pouring cup, sprue, runner and the
//                       20 mm plate are a hole; copper end chill; sand
//   z =  0.020 .. 0.060 sand (full section)
// so the cavity is a true 3D hole, and its opening (the top of the pouring
// cup, 30 x 20 mm) lies on the mould's top face y = 0.1 m. All hexahedra.
//   gmsh -3 -format msh22 gravity_plate_3d.geo -o gravity_plate_3d.msh
// Physical names: volumes "sand" (1), "chill" (2); surfaces "cavity" (11),
// "inlet" (12), "outer" (13).

// coarse section (the .msh is committed): cells and grading per grid column
// (x) and row (y)
nx[] = {3, 2, 3, 12, 2, 2};
px[] = {0.6, 1, 1, 1, 1, 1.25};
ny[] = {3, 2, 4, 2, 2};
py[] = {0.6, 1, 1, 1, 1};

Include "gravity_plate_section.geo";

// slabs: thickness, layers (cumulative fractions grade the walls towards the cavity)
zs[] = {-0.040, 0.0, 0.020, 0.060};

sand[] = {};
chill[] = {};
cav[] = {};
inl[] = {};
out[] = {};
NB = #blk[];
// move the section down to the bottom face of the mould
Translate {0, 0, zs[0]} { Surface{blk[]}; }
NH = #hl[];
NV = #vl[];
For k In {0:NB - 1}
  base[k] = blk[k];
EndFor
out[] += blk[];   // the bottom face z = -0.040
For s In {0:2}
  dz = zs[s + 1] - zs[s];
  For k In {0:NB - 1}
    If (s == 0)
      e[] = Extrude {0, 0, dz} { Surface{base[k]}; Layers{ {1, 1}, {0.6, 1} }; Recombine; };
    EndIf
    If (s == 1)
      e[] = Extrude {0, 0, dz} { Surface{base[k]}; Layers{3}; Recombine; };
    EndIf
    If (s == 2)
      e[] = Extrude {0, 0, dz} { Surface{base[k]}; Layers{ {1, 1}, {0.4, 1} }; Recombine; };
    EndIf
    i = k % (NX - 1);
    j = (k - i) / (NX - 1);
    base[k] = e[0];
    vol = e[1];
    // lateral faces, in the order of the block's curve loop: bottom, right, top, left edge
    lh[j * (NX - 1) + i] = e[2];
    lv[j * NX + i + 1] = e[3];
    lh[(j + 1) * (NX - 1) + i] = e[4];
    lv[j * NX + i] = e[5];
    If (s == 1 && kind[k] == 1)
      cavvol[] += vol;   // meshed, but in no physical group: the hole
    EndIf
    If (s == 1 && kind[k] == 2)
      chill[] += vol;
    EndIf
    If (s != 1 || kind[k] == 0)
      sand[] += vol;
    EndIf
    // bottom and top of the cavity blocks
    If (s == 0 && kind[k] == 1)
      cav[] += e[0];
    EndIf
    If (s == 1 && kind[k] == 1)
      cav[] += e[0];
    EndIf
    If (s == 2)
      out[] += e[0];   // the top face z = 0.060
    EndIf
  EndFor
  // lateral faces of this slab: in the cavity slab the 2D roles hold, in the
  // sand slabs every block is mould (role 3 for the outside, else interior)
  For m In {0:NH - 1}
    If (s == 1)
      If (hrole[m] == 1)
        cav[] += lh[m];
      EndIf
      If (hrole[m] == 2)
        inl[] += lh[m];
      EndIf
      If (hrole[m] == 3)
        out[] += lh[m];
      EndIf
    EndIf
    If (s != 1 && (hrole[m] == 2 || hrole[m] == 3))
      out[] += lh[m];
    EndIf
  EndFor
  For m In {0:NV - 1}
    If (s == 1)
      If (vrole[m] == 1)
        cav[] += lv[m];
      EndIf
      If (vrole[m] == 2)
        inl[] += lv[m];
      EndIf
      If (vrole[m] == 3)
        out[] += lv[m];
      EndIf
    EndIf
    If (s != 1 && (vrole[m] == 2 || vrole[m] == 3))
      out[] += lv[m];
    EndIf
  EndFor
EndFor

Physical Volume("sand", 1) = sand[];
Physical Volume("chill", 2) = chill[];
Physical Surface("cavity", 11) = cav[];
Physical Surface("inlet", 12) = inl[];
Physical Surface("outer", 13) = out[];
