#ifndef sphcast_common_input_error_h
#define sphcast_common_input_error_h

#include <stdexcept>
#include <string>

namespace sphcast
{
  /**
   * A user error in the input: a file, a parameter and what is allowed.
   *
   * The command line catches it, prints one line
   * `sphcast: error: FILE: PARAMETER: MESSAGE (allowed: ALLOWED)` and exits
   * with status 2 before anything is written.
   */
  class InputError : public std::runtime_error
  {
  public:
    /**
     * @param file      the input file (or "command line")
     * @param parameter the parameter path, `Section/Name`, or empty
     * @param message   what is wrong with the value
     * @param allowed   what would be accepted, or empty
     */
    InputError(const std::string &file,
               const std::string &parameter,
               const std::string &message,
               const std::string &allowed = "");

    /// The input file.
    const std::string file;
    /// The parameter path, `Section/Name`.
    const std::string parameter;
    /// What would be accepted.
    const std::string allowed;
  };
} // namespace sphcast

#endif
