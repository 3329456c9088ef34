#ifndef sphcast_tests_box_surface_h
#define sphcast_tests_box_surface_h

#include <array>
#include <vector>

namespace sphcast
{
  namespace testing
  {
    using Corner = std::array<double, 3>;

    /// The 12 triangles of the box [lo, hi], counter-clockwise seen from
    /// outside (two per face).
    inline std::vector<std::array<Corner, 3>>
    box_triangles(const Corner &lo, const Corner &hi)
    {
      auto c = [&](const int i) {
        return Corner{(i & 1) ? hi[0] : lo[0],
                      (i & 2) ? hi[1] : lo[1],
                      (i & 4) ? hi[2] : lo[2]};
      };
      const int                          faces[6][4] = {{0, 2, 3, 1},
                                                        {4, 5, 7, 6},
                                                        {0, 1, 5, 4},
                                                        {2, 6, 7, 3},
                                                        {0, 4, 6, 2},
                                                        {1, 3, 7, 5}};
      std::vector<std::array<Corner, 3>> t;
      for (const auto &f : faces)
        {
          t.push_back({c(f[0]), c(f[1]), c(f[2])});
          t.push_back({c(f[0]), c(f[2]), c(f[3])});
        }
      return t;
    }
  } // namespace testing
} // namespace sphcast

#endif
