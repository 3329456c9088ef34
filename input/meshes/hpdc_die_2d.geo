// High-pressure die casting, 2D plan view: H13 steel die around a
// 100 x 40 mm plate cavity fed by a 20 mm gate from the shot sleeve, with four
// cooling channels (r = 4 mm). Metres.
//   gmsh -2 -format msh22 hpdc_die_2d.geo -o hpdc_die_2d.msh
// Physical names: surface "die" (1); curves "cavity" (11), "gate" (12),
// "outer" (13), "cooling_channel" (14). See hpdc_die_section.geo for the
// drawing. The cavity is not meshed; "cavity" + "gate" close its outline, the
// gate opening lies on the die face y = -0.045 m.

// cells and grading per grid column (x), row (y), and radially around the
// channels; progressions make the cells shrink towards the cavity
nx[] = {8, 4, 6, 4, 6, 4, 6, 4, 8};
px[] = {0.85, 1, 1, 1, 1, 1, 1, 1, 1 / 0.85};
ny[] = {6, 6, 3, 12, 3, 6, 6};
py[] = {1, 1, 1, 1, 1, 1, 1 / 0.8};
nr = 3;
pr = 0.8;

Include "hpdc_die_section.geo";

die[] = {};
For k In {0:#blk[] - 1}
  If (kind[blkof[k]] != 1)
    die[] += blk[k];
  EndIf
EndFor
cav[] = {};
gate[] = {};
out[] = {};
For k In {0:#hl[] - 1}
  If (hrole[k] == 1)
    cav[] += hl[k];
  EndIf
  If (hrole[k] == 2)
    gate[] += hl[k];
  EndIf
  If (hrole[k] == 3)
    out[] += hl[k];
  EndIf
EndFor
For k In {0:#vl[] - 1}
  If (vrole[k] == 1)
    cav[] += vl[k];
  EndIf
  If (vrole[k] == 2)
    gate[] += vl[k];
  EndIf
  If (vrole[k] == 3)
    out[] += vl[k];
  EndIf
EndFor

Physical Surface("die", 1) = die[];
Physical Curve("cavity", 11) = cav[];
Physical Curve("gate", 12) = gate[];
Physical Curve("outer", 13) = out[];
Physical Curve("cooling_channel", 14) = chan[];
