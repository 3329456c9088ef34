#ifndef sphcast_common_verification_h
#define sphcast_common_verification_h

#include <cmath>
#include <string>
#include <vector>

namespace sphcast
{
  /**
   * One row of the verification table: a computed quantity against its
   * reference (analytic or measured) with the tolerance it must meet.
   * `sphcast verify` prints these and writes them to verify.json; the ctest
   * suites assert the same rows, so the two can never disagree.
   */
  struct VerificationCheck
  {
    /// Case name, e.g. "coupled_half_spaces_a356_h13".
    std::string case_name;
    /// Quantity checked, with its unit, e.g. "interface temperature [K]".
    std::string quantity;
    /// Computed value.
    double value = 0.;
    /// Reference value.
    double reference = 0.;
    /// Error measure used against the tolerance (relative unless stated).
    double error = 0.;
    /// Largest acceptable error.
    double tolerance = 0.;
    /// Wall time of the case that produced this row [s].
    double wall_time_s = 0.;

    /// Whether the check holds (a NaN never passes).
    bool
    passed() const
    {
      return std::isfinite(error) && std::isfinite(value) && error <= tolerance;
    }
  };

  /**
   * Build a row whose error is |value - reference| / |reference| (or the
   * absolute difference when the reference is zero).
   */
  inline VerificationCheck
  relative_check(const std::string &case_name,
                 const std::string &quantity,
                 const double       value,
                 const double       reference,
                 const double       tolerance)
  {
    VerificationCheck c;
    c.case_name = case_name;
    c.quantity  = quantity;
    c.value     = value;
    c.reference = reference;
    c.error     = reference != 0. ?
                    std::abs(value - reference) / std::abs(reference) :
                    std::abs(value - reference);
    c.tolerance = tolerance;
    return c;
  }

  /// A row whose error is the given measure (an L2 norm, a count, ...).
  inline VerificationCheck
  measured_check(const std::string &case_name,
                 const std::string &quantity,
                 const double       value,
                 const double       reference,
                 const double       error,
                 const double       tolerance)
  {
    VerificationCheck c;
    c.case_name = case_name;
    c.quantity  = quantity;
    c.value     = value;
    c.reference = reference;
    c.error     = error;
    c.tolerance = tolerance;
    return c;
  }
} // namespace sphcast

#endif
