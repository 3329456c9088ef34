// The 2D sand mould with chill (mould_chill_2d.geo) extruded 60 mm in z:
// a through-cavity of 100 x 40 mm. Millimetres; structured hexahedra.
// gmsh -3 -format msh22 mould_chill_3d.geo
// Physical names: volumes sand, chill; surfaces cavity, outer.
skip_physicals_2d = 1;
Include "mould_chill_2d.geo";
n_sand = #sand[];
out[] = Extrude {0, 0, 60} { Surface{sand[], chill[]}; Layers{3}; Recombine; };
sandv[] = {};
chillv[] = {};
For k In {0:n_sand}
  If (k < n_sand)
    sandv[] += out[6 * k + 1];
  Else
    chillv[] += out[6 * k + 1];
  EndIf
EndFor
Physical Volume("sand", 1) = sandv[];
Physical Volume("chill", 2) = chillv[];
cav[] = Surface In BoundingBox{49.9, 39.9, -0.1, 150.1, 80.1, 60.1};
e = 0.1;
outer[] = Surface In BoundingBox{-e, -e, -e, e, 100 + e, 60 + e};
outer[] += Surface In BoundingBox{200 - e, -e, -e, 200 + e, 100 + e, 60 + e};
outer[] += Surface In BoundingBox{-e, -e, -e, 200 + e, e, 60 + e};
outer[] += Surface In BoundingBox{-e, 100 - e, -e, 200 + e, 100 + e, 60 + e};
outer[] += Surface In BoundingBox{-e, -e, -e, 200 + e, 100 + e, e};
outer[] += Surface In BoundingBox{-e, -e, 60 - e, 200 + e, 100 + e, 60 + e};
Physical Surface("cavity", 3) = cav[];
Physical Surface("outer", 4) = outer[];
