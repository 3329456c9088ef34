// Gravity-poured plate, 2D: silica-sand mould around a pouring cup, sprue,
// runner and plate cavity, with a copper end chill. Metres.
//   gmsh -2 -format msh22 gravity_plate_2d.geo -o gravity_plate_2d.msh
// Physical names: surfaces "sand" (1), "chill" (2); curves "cavity" (11),
// "inlet" (12), "outer" (13). See gravity_plate_section.geo for the drawing.
// The cavity is not meshed; "cavity" + "inlet" close its outline, "inlet"
// (the top of the pouring cup, y = 0.1 m) lies on the mould's top face.

// cells and grading per grid column (x) and row (y); progressions make the
// cells shrink towards the cavity
nx[] = {9, 4, 8, 32, 6, 5};
px[] = {0.85, 1, 1, 1, 1, 1.12};
ny[] = {9, 4, 13, 6, 6};
py[] = {0.85, 1, 1, 1, 1};

Include "gravity_plate_section.geo";

sand[] = {};
chill[] = {};
For k In {0:#blk[] - 1}
  If (kind[k] == 0)
    sand[] += blk[k];
  EndIf
  If (kind[k] == 2)
    chill[] += blk[k];
  EndIf
EndFor
cav[] = {};
inl[] = {};
out[] = {};
For k In {0:#hl[] - 1}
  If (hrole[k] == 1)
    cav[] += hl[k];
  EndIf
  If (hrole[k] == 2)
    inl[] += hl[k];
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
    inl[] += vl[k];
  EndIf
  If (vrole[k] == 3)
    out[] += vl[k];
  EndIf
EndFor

Physical Surface("sand", 1) = sand[];
Physical Surface("chill", 2) = chill[];
Physical Curve("cavity", 11) = cav[];
Physical Curve("inlet", 12) = inl[];
Physical Curve("outer", 13) = out[];
Mesh.ElementOrder = 1;
