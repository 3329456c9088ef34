// TriangleSurface: the checks a part must pass before a mould is built
// around it, each against a surface whose defect is known.
#include <box_surface.h>
#include <gtest/gtest.h>
#include <sphcast/prepare/triangle_surface.h>

using sphcast::prepare::Point3;
using sphcast::prepare::TriangleSurface;

namespace
{
  using Triangles = std::vector<std::array<Point3, 3>>;

  /// The 12 outward triangles of the box [lo, hi].
  Triangles
  box(const Point3 &lo, const Point3 &hi)
  {
    return sphcast::testing::box_triangles(lo, hi);
  }
} // namespace

TEST(TriangleSurface, ClosedBoxPassesWithItsVolumeAreaAndThickness)
{
  const TriangleSurface s(box({0, 0, 0}, {0.1, 0.02, 0.05}), 1e-12);
  EXPECT_EQ(s.check(), "");
  EXPECT_EQ(s.n_vertices(), 8u);
  EXPECT_NEAR(s.enclosed_volume(), 1e-4, 1e-18);
  EXPECT_NEAR(s.area(), 2 * (0.002 + 0.005 + 0.001), 1e-15);
  // The two 100 x 50 faces (62 % of the area) see 20 mm across; the
  // thinnest 5 % is that wall.
  EXPECT_NEAR(s.thickness(0.05), 0.02, 1e-12);
  // The 100 mm rays from the 20 x 50 ends are the thickest 12.5 %.
  EXPECT_NEAR(s.thickness(0.95), 0.1, 1e-12);
}

TEST(TriangleSurface, OpenSurfaceIsRefusedWithThePlace)
{
  auto t = box({0, 0, 0}, {1, 1, 1});
  t.pop_back();
  const std::string defect = TriangleSurface(t, 1e-12).check();
  EXPECT_NE(defect.find("open"), std::string::npos) << defect;
  EXPECT_NE(defect.find(" m"), std::string::npos) << defect;
}

TEST(TriangleSurface, OneFlippedTriangleIsNotConsistentlyOriented)
{
  auto t = box({0, 0, 0}, {1, 1, 1});
  std::swap(t[3][1], t[3][2]);
  const std::string defect = TriangleSurface(t, 1e-12).check();
  EXPECT_NE(defect.find("not consistently oriented"), std::string::npos)
    << defect;
}

TEST(TriangleSurface, InwardSurfaceIsRefused)
{
  auto t = box({0, 0, 0}, {1, 1, 1});
  for (auto &tri : t)
    std::swap(tri[1], tri[2]);
  const std::string defect = TriangleSurface(t, 1e-12).check();
  EXPECT_NE(defect.find("inward"), std::string::npos) << defect;
}

TEST(TriangleSurface, TwoOverlappingBoxesIntersectThemselves)
{
  auto t = box({0, 0, 0}, {1, 1, 1});
  for (const auto &tri : box({0.5, 0.3, 0.2}, {1.5, 0.7, 0.6}))
    t.push_back(tri);
  const std::string defect = TriangleSurface(t, 1e-12).check();
  EXPECT_NE(defect.find("intersects itself"), std::string::npos) << defect;
  // Two boxes apart are two closed shells: no defect of these kinds.
  auto apart = box({0, 0, 0}, {1, 1, 1});
  for (const auto &tri : box({2, 0, 0}, {3, 1, 1}))
    apart.push_back(tri);
  EXPECT_EQ(TriangleSurface(apart, 1e-12).check(), "");
}

TEST(TriangleSurface, DegenerateTriangleIsRefused)
{
  auto t = box({0, 0, 0}, {1, 1, 1});
  // Welding at 10 m merges every corner of a 1 m box.
  EXPECT_NE(TriangleSurface(t, 10.).check().find("no area"), std::string::npos);
}

TEST(TriangleSurface, OrientRepairsArbitrarilyFlippedFaces)
{
  auto t = box({0, 0, 0}, {0.3, 0.2, 0.1});
  for (std::size_t i = 0; i < t.size(); i += 3)
    std::swap(t[i][1], t[i][2]);
  for (auto &tri : t) // and then all of them: orient() must also turn it out
    std::swap(tri[0], tri[1]);
  TriangleSurface s(t, 1e-12);
  EXPECT_NE(s.check(), "");
  s.orient();
  EXPECT_EQ(s.check(), "");
  EXPECT_NEAR(s.enclosed_volume(), 0.006, 1e-15);
}
