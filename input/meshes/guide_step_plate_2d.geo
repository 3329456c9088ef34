// Stepped plate in a sand mould, 2D section (the worked example of
// docs/user_guide.md). Metres; x to the right, y up, gravity along -y.
//   gmsh -2 -format msh22 guide_step_plate_2d.geo -o guide_step_plate_2d.msh
// Physical names: surface "sand" (1); curves "cavity" (11), "inlet" (12),
// "outer" (13). The cavity is a hole in the mesh; "cavity" + "inlet" close
// its outline, "inlet" (the top of the sprue) lies on the mould's top face.
SetFactory("OpenCASCADE");
mm = 1e-3;

// The sand block, and the cavity as four rectangles {x, y, 0, width, height}
// that touch: sprue, runner, thick step, thin step.
Rectangle(1) = {-30 * mm, -30 * mm, 0, 200 * mm, 100 * mm};
Rectangle(2) = {0, 0, 0, 12 * mm, 70 * mm};
Rectangle(3) = {12 * mm, 0, 0, 24 * mm, 12 * mm};
Rectangle(4) = {36 * mm, 0, 0, 60 * mm, 36 * mm};
Rectangle(5) = {96 * mm, 0, 0, 44 * mm, 16 * mm};
BooleanDifference(10) = {Surface{1}; Delete;}{Surface{2:5}; Delete;};

// The cavity wall: every curve inside the cavity's bounding box (taken
// before the inlet exists, which lies in that box too). The outer faces:
// the rest of the block's boundary.
e = 1e-6;
cavity[] = Curve In BoundingBox{-e, -e, -e, 140 * mm + e, 70 * mm + e, e};
outer[] = Abs(Boundary{Surface{10};});
outer[] -= cavity[];

// The inlet closes the outline across the sprue's mouth; it is a face of
// no cell (deal.II skips it), the SPH side and cavity_export.py use it.
a[] = Point In BoundingBox{-e, 70 * mm - e, -e, e, 70 * mm + e, e};
b[] = Point In BoundingBox{12 * mm - e, 70 * mm - e, -e, 12 * mm + e, 70 * mm + e, e};
Line(100) = {a[0], b[0]};

Physical Surface("sand", 1) = {10};
Physical Curve("cavity", 11) = cavity[];
Physical Curve("inlet", 12) = {100};
Physical Curve("outer", 13) = outer[];

// Cells of about 3 mm along the cavity, 8 mm at the outer faces; all
// quadrilaterals (deal.II needs them): Delaunay triangles recombined.
MeshSize{:} = 8 * mm;
MeshSize{PointsOf{Curve{cavity[]};}} = 3 * mm;
Mesh.Algorithm = 6;
Mesh.RecombineAll = 1;
Mesh.ElementOrder = 1;
