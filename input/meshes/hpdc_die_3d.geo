// High-pressure die casting, 3D: the plan view of hpdc_die_section.geo
// (x, y; metres) extruded through the depth z in three slabs:
//   z = -0.030 .. 0      moving die half (full section)
//   z =  0     .. 0.004  the cavity slab: the 100 x 40 x 4 mm plate and the
//                        20 x 45 x 4 mm gate/runner are a hole
//   z =  0.004 .. 0.034  fixed die half (full section)
// The cooling channels (r = 4 mm) are cylinders along z through the whole
// die. The gate opening (20 x 4 mm) lies on the die face y = -0.045 m, where
// the shot sleeve docks. All hexahedra.
//   gmsh -3 -format msh22 hpdc_die_3d.geo -o hpdc_die_3d.msh
// Physical names: volume "die" (1); surfaces "cavity" (11), "gate" (12),
// "outer" (13), "cooling_channel" (14).

// coarse plan view (the .msh is committed): cells and grading per grid
// column (x), row (y), and radially around the channels
nx[] = {2, 2, 4, 1, 3, 1, 4, 2, 2};
px[] = {0.6, 1, 1, 1, 1, 1, 1, 1, 1 / 0.6};
ny[] = {2, 4, 1, 5, 1, 4, 2};
py[] = {1, 1, 1, 1, 1, 1, 1 / 0.6};
nr = 1;
pr = 1;

Include "hpdc_die_section.geo";

zs[] = {-0.030, 0.0, 0.004, 0.034};

die[] = {};
cav[] = {};
gate[] = {};
out[] = {};
chn[] = {};
NB = #blk[];
// move the section down to the bottom face of the mould
Translate {0, 0, zs[0]} { Surface{blk[]}; }
For k In {0:NB - 1}
  base[k] = blk[k];
EndFor
out[] += blk[];   // the face z = -0.030
For s In {0:2}
  dz = zs[s + 1] - zs[s];
  For k In {0:NB - 1}
    If (s == 0)
      e[] = Extrude {0, 0, dz} { Surface{base[k]}; Layers{ {1, 1}, {0.6, 1} }; Recombine; };
    EndIf
    If (s == 1)
      e[] = Extrude {0, 0, dz} { Surface{base[k]}; Layers{1}; Recombine; };
    EndIf
    If (s == 2)
      e[] = Extrude {0, 0, dz} { Surface{base[k]}; Layers{ {1, 1}, {0.4, 1} }; Recombine; };
    EndIf
    b = blkof[k];
    i = b % (NX - 1);
    j = (b - i) / (NX - 1);
    base[k] = e[0];
    If (blkpatch[k] == -1)
      lh[j * (NX - 1) + i] = e[2];
      lv[j * NX + i + 1] = e[3];
      lh[(j + 1) * (NX - 1) + i] = e[4];
      lv[j * NX + i] = e[5];
    EndIf
    If (blkpatch[k] == 0)
      lh[j * (NX - 1) + i] = e[2];
    EndIf
    If (blkpatch[k] == 1)
      lv[j * NX + i + 1] = e[2];
    EndIf
    If (blkpatch[k] == 2)
      lh[(j + 1) * (NX - 1) + i] = e[2];
    EndIf
    If (blkpatch[k] == 3)
      lv[j * NX + i] = e[2];
    EndIf
    If (blkpatch[k] != -1)
      chn[] += e[4];
    EndIf
    If (s != 1 || kind[b] != 1)
      die[] += e[1];
    EndIf
    If (s < 2 && kind[b] == 1)
      cav[] += e[0];   // floor (s = 0) and ceiling (s = 1) of the cavity
    EndIf
    If (s == 2)
      out[] += e[0];   // the face z = 0.034
    EndIf
  EndFor
  For m In {0:#hl[] - 1}
    If (s == 1 && hrole[m] == 1)
      cav[] += lh[m];
    EndIf
    If (s == 1 && hrole[m] == 2)
      gate[] += lh[m];
    EndIf
    If (hrole[m] == 3 || (s != 1 && hrole[m] == 2))
      out[] += lh[m];
    EndIf
  EndFor
  For m In {0:#vl[] - 1}
    If (s == 1 && vrole[m] == 1)
      cav[] += lv[m];
    EndIf
    If (s == 1 && vrole[m] == 2)
      gate[] += lv[m];
    EndIf
    If (vrole[m] == 3 || (s != 1 && vrole[m] == 2))
      out[] += lv[m];
    EndIf
  EndFor
EndFor

Physical Volume("die", 1) = die[];
Physical Surface("cavity", 11) = cav[];
Physical Surface("gate", 12) = gate[];
Physical Surface("outer", 13) = out[];
Physical Surface("cooling_channel", 14) = chn[];
