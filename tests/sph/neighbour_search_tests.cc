// The cell list must return exactly the brute-force neighbour set, also with
// periodic directions and for query points outside the cloud.
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <openmp_team.h>
#include <random>
#include <set>
#include <sphcast/sph/neighbour_search.h>
#include <utility>

using namespace sphcast::sph;

namespace
{
  template <int dim>
  std::vector<Vec<dim>>
  random_points(const std::size_t n, const double L, const unsigned seed)
  {
    std::mt19937                     gen(seed);
    std::uniform_real_distribution<> u(-0.2 * L, L);
    std::vector<Vec<dim>>            x(n);
    for (auto &p : x)
      for (int d = 0; d < dim; ++d)
        p[d] = u(gen);
    return x;
  }

  /// A cell list periodic over [-0.2 L, L) in the directions @p periodic,
  /// the period of random_points().
  template <int dim>
  CellList<dim>
  cells_with_period(const std::array<bool, dim> &periodic, const double L)
  {
    CellList<dim> cells;
    for (int d = 0; d < dim; ++d)
      if (periodic[d])
        cells.set_periodicity(d, -0.2 * L, L);
    return cells;
  }

  template <int dim>
  void
  compare_with_brute_force(const std::array<bool, dim> &periodic)
  {
    const double  L = 1.0, radius = 0.073;
    auto          x = random_points<dim>(dim == 3 ? 3000 : 2000, L, 42 + dim);
    CellList<dim> cells = cells_with_period<dim>(periodic, L);
    cells.build(x, radius);
    ASSERT_GT(cells.n_cells(), 1u);
    std::size_t n_pairs = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      {
        std::set<std::size_t> found;
        cells.for_each_neighbour(
          i, x, radius, [&](std::size_t j, const Vec<dim> &r, double d) {
            EXPECT_TRUE(found.insert(j).second);
            EXPECT_LT(d, radius);
            EXPECT_NEAR(norm(r), d, 1e-14);
            Vec<dim> rr = x[i] - x[j];
            for (int k = 0; k < dim; ++k)
              if (periodic[k])
                rr[k] -= 1.2 * L * std::round(rr[k] / (1.2 * L));
            EXPECT_NEAR(norm(rr - r), 0., 1e-14);
          });
        std::set<std::size_t> brute;
        for (std::size_t j = 0; j < x.size(); ++j)
          {
            if (j == i)
              continue;
            Vec<dim> r = x[i] - x[j];
            for (int k = 0; k < dim; ++k)
              if (periodic[k])
                r[k] -= 1.2 * L * std::round(r[k] / (1.2 * L));
            if (norm(r) < radius)
              brute.insert(j);
          }
        EXPECT_EQ(found, brute) << "point " << i;
        n_pairs += brute.size();
      }
    // The test means something only if there are many pairs.
    EXPECT_GT(n_pairs, x.size());
  }
} // namespace

TEST(CellList, EqualsBruteForce2D)
{
  compare_with_brute_force<2>({false, false});
}

TEST(CellList, EqualsBruteForce3D)
{
  compare_with_brute_force<3>({false, false, false});
}

TEST(CellList, EqualsBruteForcePeriodic2D)
{
  compare_with_brute_force<2>({true, false});
  compare_with_brute_force<2>({false, true});
  compare_with_brute_force<2>({true, true});
}

TEST(CellList, EqualsBruteForcePeriodic3D)
{
  compare_with_brute_force<3>({true, false, true});
}

TEST(CellList, PointQueriesAndPermutation)
{
  auto         x = random_points<2>(500, 1., 7);
  CellList<2>  cells;
  const double radius = 0.1;
  cells.build(x, radius);
  // Points outside the cloud.
  for (const Vec<2> p :
       {Vec<2>{{-0.25, 0.5}}, Vec<2>{{5., 5.}}, Vec<2>{{1.05, -0.25}}})
    {
      std::size_t n_found = 0, n_brute = 0;
      cells.for_each_point_near(
        p, x, radius, [&](std::size_t, const Vec<2> &, double) { ++n_found; });
      for (const auto &q : x)
        n_brute += norm(p - q) < radius;
      EXPECT_EQ(n_found, n_brute);
    }
  // sorted_indices is a permutation.
  auto s = cells.sorted_indices();
  std::sort(s.begin(), s.end());
  for (std::size_t i = 0; i < s.size(); ++i)
    ASSERT_EQ(s[i], i);
  CellList<2> tiny;
  tiny.set_periodicity(0, 0., 0.2);
  EXPECT_THROW(tiny.build(x, radius), std::invalid_argument);
}

// Groups (fluid / boundary in Simulation): each group is one range of the
// sorted order; a group query returns exactly the brute-force neighbours of
// that group, and the "later" query visits every pair of a group exactly
// once, also across a periodic direction (the symmetric pair loops).
template <int dim>
void
check_groups_and_pairs(const std::array<bool, dim> &periodic)
{
  const double  L = 1.0, radius = 0.09;
  auto          x     = random_points<dim>(dim == 3 ? 2500 : 1500, L, 11 + dim);
  CellList<dim> cells = cells_with_period<dim>(periodic, L);
  const auto    group_of = [](const std::size_t i) {
    return (i % 3 == 0) ? 1u : 0u;
  };
  cells.build(x, radius, 2, group_of);
  ASSERT_EQ(cells.n_groups(), 2u);
  const auto &sorted = cells.sorted_indices();
  for (unsigned g = 0; g < 2; ++g)
    {
      const auto range = cells.group_range(g);
      for (std::size_t k = range.first; k < range.second; ++k)
        ASSERT_EQ(group_of(sorted[k]), g);
    }
  EXPECT_EQ(cells.group_range(0).second, cells.group_range(1).first);
  EXPECT_EQ(cells.group_range(1).second, x.size());

  const auto min_image = [&](std::size_t i, std::size_t j) {
    Vec<dim> r = x[i] - x[j];
    for (int k = 0; k < dim; ++k)
      if (periodic[k])
        r[k] -= 1.2 * L * std::round(r[k] / (1.2 * L));
    return r;
  };
  // Pairs of group 0, each once, against brute force.
  std::set<std::pair<std::size_t, std::size_t>> found, brute;
  const auto                                    range = cells.group_range(0);
  for (std::size_t k = range.first; k < range.second; ++k)
    cells.for_each_later_neighbour(
      k, x, radius, [&](std::size_t j, const Vec<dim> &r, double d) {
        const std::size_t i = sorted[k];
        EXPECT_EQ(group_of(j), 0u);
        EXPECT_NEAR(norm(min_image(i, j) - r), 0., 1e-14);
        EXPECT_LT(d, radius);
        EXPECT_TRUE(found.insert({std::min(i, j), std::max(i, j)}).second)
          << "pair visited twice";
      });
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j)
      if (group_of(i) == 0 && group_of(j) == 0 &&
          norm(min_image(i, j)) < radius)
        brute.insert({i, j});
  EXPECT_EQ(found, brute);
  EXPECT_GT(brute.size(), x.size() / 2);

  // One group's neighbours, and all groups together.
  for (std::size_t i = 0; i < x.size(); i += 7)
    {
      std::set<std::size_t> in_group1, all;
      cells.for_each_neighbour_in_group(
        i, 1, x, radius, [&](std::size_t j, const Vec<dim> &, double) {
          in_group1.insert(j);
        });
      cells.for_each_neighbour(i,
                               x,
                               radius,
                               [&](std::size_t j, const Vec<dim> &, double) {
                                 all.insert(j);
                               });
      std::set<std::size_t> b1, ball;
      for (std::size_t j = 0; j < x.size(); ++j)
        if (j != i && norm(min_image(i, j)) < radius)
          {
            ball.insert(j);
            if (group_of(j) == 1)
              b1.insert(j);
          }
      EXPECT_EQ(in_group1, b1);
      EXPECT_EQ(all, ball);
    }
}

TEST(CellList, GroupsAndEachPairOnce2D)
{
  check_groups_and_pairs<2>({false, false});
  check_groups_and_pairs<2>({true, false});
}

TEST(CellList, GroupsAndEachPairOnce3D)
{
  check_groups_and_pairs<3>({false, false, false});
  check_groups_and_pairs<3>({true, true, false});
}

// CellList::mark_cells_near_group(): no point of a cell marked "not near"
// has a neighbour of the group within the radius (the boundary pass skips
// those points), while cells far from the group are marked so (else the
// skip would save nothing). The group sits in a corner of the cloud; with a
// periodic direction its images across the period count as near.
template <int dim>
void
check_cells_near_group(const std::array<bool, dim> &periodic)
{
  const double  L = 1.0, radius = 0.09;
  auto          x     = random_points<dim>(dim == 3 ? 4000 : 2500, L, 5 + dim);
  CellList<dim> cells = cells_with_period<dim>(periodic, L);
  // Group 0: the points near the lower corner (-0.2 L, ...).
  const auto group_of = [&](const std::size_t i) {
    double r2 = 0.;
    for (int d = 0; d < dim; ++d)
      r2 += (x[i][d] + 0.2 * L) * (x[i][d] + 0.2 * L);
    return r2 < 0.5 * 0.5 * L * L ? 0u : 1u;
  };
  cells.build(x, radius, 2, group_of);
  std::vector<std::uint8_t> near;
  cells.mark_cells_near_group(0, near);
  ASSERT_EQ(near.size(), cells.n_cells());
  std::size_t n_skipped = 0, n_with_group_neighbour = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    {
      bool has = false;
      for (std::size_t j = 0; j < x.size() && !has; ++j)
        {
          if (j == i || group_of(j) != 0)
            continue;
          Vec<dim> r = x[i] - x[j];
          for (int k = 0; k < dim; ++k)
            if (periodic[k])
              r[k] -= 1.2 * L * std::round(r[k] / (1.2 * L));
          has = norm(r) < radius;
        }
      n_with_group_neighbour += has;
      if (!near[cells.cell_of(i)])
        {
          ++n_skipped;
          EXPECT_FALSE(has)
            << "point " << i << " has a group-0 neighbour in a cell marked far";
        }
    }
  EXPECT_GT(n_with_group_neighbour, x.size() / 20);
  EXPECT_GT(n_skipped, x.size() / 2);
  // The group's own points are all in marked cells.
  for (std::size_t i = 0; i < x.size(); ++i)
    if (group_of(i) == 0)
      EXPECT_TRUE(near[cells.cell_of(i)]);
}

TEST(CellList, CellsNearGroupHoldEveryNeighbour)
{
  check_cells_near_group<2>({false, false});
  check_cells_near_group<2>({true, true});
  check_cells_near_group<3>({false, false, false});
  check_cells_near_group<3>({true, false, true});
}

// The grouped build on two threads (the points' cells found in parallel,
// the bounding box merged from the threads' boxes) gives the list of one
// thread: the same order, the same group ranges, the same cells.
TEST(CellList, TwoThreadsBuildTheListOfOne)
{
  const double L = 1.0, radius = 0.073;
  const auto   x        = random_points<3>(20000, L, 7);
  const auto   group_of = [&](const std::size_t i) { return x[i][2] < 0.3; };
  const int    team     = sphcast::testing::openmp_team_of(2);
  if (team != 2)
    GTEST_SKIP() << "OpenMP gives " << team << " thread(s) here";
  CellList<3> one, two;
  one.build(x, radius, 2, group_of, 1);
  two.build(x, radius, 2, group_of, 2);
  ASSERT_GT(one.n_cells(), 1000u);
  EXPECT_EQ(one.n_cells(), two.n_cells());
  EXPECT_EQ(one.sorted_indices(), two.sorted_indices());
  for (unsigned g = 0; g < 2; ++g)
    EXPECT_EQ(one.group_range(g), two.group_range(g));
  // Both groups hold points: the ranges are not trivially equal.
  EXPECT_GT(one.group_range(0).second, one.group_range(0).first);
  EXPECT_GT(one.group_range(1).second, one.group_range(1).first);
  for (std::size_t i = 0; i < x.size(); i += 97)
    EXPECT_EQ(one.cell_of(i), two.cell_of(i));
}
