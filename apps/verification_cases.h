#ifndef sphcast_apps_verification_cases_h
#define sphcast_apps_verification_cases_h

#include <functional>
#include <sphcast/common/verification.h>
#include <string>
#include <vector>

namespace sphcast
{
  /**
   * A named verification case of `sphcast verify`: runs a scene with a known
   * answer and returns its rows. @p quick selects the resolution the ctest
   * suite uses; the full variant refines further.
   */
  struct VerificationCase
  {
    std::string                                               name;
    std::string                                               description;
    std::function<std::vector<VerificationCheck>(bool quick)> run;
  };

  /// Every verification case, in the order `sphcast verify` runs them.
  std::vector<VerificationCase>
  verification_cases();
} // namespace sphcast

#endif
