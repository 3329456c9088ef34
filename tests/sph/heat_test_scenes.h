// The heat test scenes live in the library
// (verification/heat_reference_scenes.h), so that `sphcast bench` sweeps the
// very scenes the tests assert.
#ifndef sphcast_tests_sph_heat_test_scenes_h
#define sphcast_tests_sph_heat_test_scenes_h

#include <sphcast/verification/heat_reference_scenes.h>

namespace sphcast
{
  namespace sph
  {
    namespace heat_test = reference;
  } // namespace sph
} // namespace sphcast

#endif
