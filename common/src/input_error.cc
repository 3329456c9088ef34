#include <sphcast/common/input_error.h>

namespace sphcast
{
  namespace
  {
    std::string
    compose(const std::string &file,
            const std::string &parameter,
            const std::string &message,
            const std::string &allowed)
    {
      std::string s = file;
      if (!parameter.empty())
        s += ": " + parameter;
      s += ": " + message;
      if (!allowed.empty())
        s += " (allowed: " + allowed + ")";
      return s;
    }
  } // namespace

  InputError::InputError(const std::string &file,
                         const std::string &parameter,
                         const std::string &message,
                         const std::string &allowed)
    : std::runtime_error(compose(file, parameter, message, allowed))
    , file(file)
    , parameter(parameter)
    , allowed(allowed)
  {}
} // namespace sphcast
