#include <cmath>
#include <cstdlib>
#include <sphcast/common/list_parsing.h>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace sphcast
{
  namespace list_parsing
  {
    std::string
    trim(const std::string &text)
    {
      const auto b = text.find_first_not_of(" \t\r\n");
      if (b == std::string::npos)
        return "";
      const auto e = text.find_last_not_of(" \t\r\n");
      return text.substr(b, e - b + 1);
    }



    std::vector<std::string>
    split(const std::string &text, const char delimiter)
    {
      std::vector<std::string> parts;
      std::string              part;
      std::istringstream       in(text);
      while (std::getline(in, part, delimiter))
        parts.push_back(trim(part));
      if (!text.empty() && text.back() == delimiter)
        parts.emplace_back();
      return parts;
    }



    std::vector<std::string>
    split_items(const std::string &text, const char delimiter)
    {
      std::vector<std::string> items;
      for (auto &part : split(text, delimiter))
        if (!part.empty())
          items.push_back(std::move(part));
      return items;
    }



    double
    to_number(const std::string &token)
    {
      const std::string t   = trim(token);
      char             *end = nullptr;
      const double      v   = std::strtod(t.c_str(), &end);
      if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v))
        throw std::invalid_argument("'" + t + "' is not a number");
      return v;
    }



    std::vector<double>
    to_numbers(const std::string &text)
    {
      std::vector<double> v;
      if (trim(text).empty())
        return v;
      for (const auto &p : split(text, ','))
        v.push_back(to_number(p));
      return v;
    }



    std::pair<std::string, std::string>
    split_named(const std::string &entry)
    {
      const auto colon = entry.find(':');
      if (colon == std::string::npos)
        throw std::invalid_argument("'" + entry + "' lacks 'name:'");
      const std::string name = trim(entry.substr(0, colon));
      if (name.empty())
        throw std::invalid_argument("'" + entry + "' has an empty name");
      return {name, trim(entry.substr(colon + 1))};
    }



    std::vector<std::pair<double, double>>
    to_table(const std::string &text)
    {
      std::vector<std::pair<double, double>> table;
      for (const auto &entry : split(trim(text), ','))
        {
          const auto colon = entry.find(':');
          if (colon == std::string::npos)
            throw std::invalid_argument("table entry '" + entry +
                                        "' is not 'x: value'");
          // the abscissa first, so that its error is the one reported
          const double x = to_number(entry.substr(0, colon));
          const double y = to_number(entry.substr(colon + 1));
          table.emplace_back(x, y);
        }
      return table;
    }
  } // namespace list_parsing
} // namespace sphcast
