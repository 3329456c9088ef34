// Sand mould with a copper chill under a rectangular cavity, in millimetres
// (the input sets Mesh/Scale = 0.001). Structured quadrilaterals so that
// deal.II can read it: gmsh -2 -format msh22 mould_chill_2d.geo
// Physical names: surfaces sand, chill; curves cavity, outer.
xs[] = {0, 50, 150, 200};
ys[] = {0, 20, 40, 80, 100};
nx[] = {3, 6, 3};
ny[] = {2, 2, 4, 2};
For j In {0:4}
  For i In {0:3}
    p[j * 4 + i] = newp;
    Point(p[j * 4 + i]) = {xs[i], ys[j], 0};
  EndFor
EndFor
// horizontal lines h(j,i) from (i,j) to (i+1,j); vertical v(j,i) from (i,j) to (i,j+1)
For j In {0:4}
  For i In {0:2}
    h[j * 3 + i] = newl;
    Line(h[j * 3 + i]) = {p[j * 4 + i], p[j * 4 + i + 1]};
    Transfinite Curve{h[j * 3 + i]} = nx[i] + 1;
  EndFor
EndFor
For j In {0:3}
  For i In {0:3}
    v[j * 4 + i] = newl;
    Line(v[j * 4 + i]) = {p[j * 4 + i], p[(j + 1) * 4 + i]};
    Transfinite Curve{v[j * 4 + i]} = ny[j] + 1;
  EndFor
EndFor
sand[] = {};
chill[] = {};
For j In {0:3}
  For i In {0:2}
    If (!(i == 1 && j == 2))
      cl = newll;
      Curve Loop(cl) = {h[j * 3 + i], v[j * 4 + i + 1], -h[(j + 1) * 3 + i], -v[j * 4 + i]};
      s = news;
      Plane Surface(s) = {cl};
      Transfinite Surface{s};
      Recombine Surface{s};
      If (i == 1 && j == 1)
        chill[] += s;
      Else
        sand[] += s;
      EndIf
    EndIf
  EndFor
EndFor
If (!Exists(skip_physicals_2d))
Physical Surface("sand", 1) = sand[];
Physical Surface("chill", 2) = chill[];
Physical Curve("cavity", 3) = {h[2 * 3 + 1], h[3 * 3 + 1], v[2 * 4 + 1], v[2 * 4 + 2]};
Physical Curve("outer", 4) = {h[0], h[1], h[2], h[12], h[13], h[14], v[0], v[4], v[8], v[12], v[3], v[7], v[11], v[15]};
EndIf
