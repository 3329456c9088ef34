#include <sphcast/common/state_archive.h>
#include <stdexcept>

namespace sphcast
{
  namespace
  {
    template <typename Map>
    const typename Map::mapped_type &
    find_entry(const Map &map, const std::string &name, const char *type)
    {
      const auto it = map.find(name);
      if (it == map.end())
        throw std::runtime_error("state archive has no " + std::string(type) +
                                 " entry '" + name + "'");
      return it->second;
    }
  } // namespace

  void
  StateArchive::put_reals(const std::string &name, std::vector<double> values)
  {
    integer_data.erase(name);
    text_data.erase(name);
    real_data[name] = std::move(values);
  }

  void
  StateArchive::put_integers(const std::string        &name,
                             std::vector<std::int64_t> values)
  {
    real_data.erase(name);
    text_data.erase(name);
    integer_data[name] = std::move(values);
  }

  void
  StateArchive::put_text(const std::string &name, std::string text)
  {
    real_data.erase(name);
    integer_data.erase(name);
    text_data[name] = std::move(text);
  }

  void
  StateArchive::put_real(const std::string &name, const double value)
  {
    put_reals(name, std::vector<double>{value});
  }

  void
  StateArchive::put_integer(const std::string &name, const std::int64_t value)
  {
    put_integers(name, std::vector<std::int64_t>{value});
  }

  const std::vector<double> &
  StateArchive::reals(const std::string &name) const
  {
    return find_entry(real_data, name, "real");
  }

  const std::vector<std::int64_t> &
  StateArchive::integers(const std::string &name) const
  {
    return find_entry(integer_data, name, "integer");
  }

  const std::string &
  StateArchive::text(const std::string &name) const
  {
    return find_entry(text_data, name, "text");
  }

  double
  StateArchive::real(const std::string &name) const
  {
    const auto &values = reals(name);
    if (values.size() != 1)
      throw std::runtime_error("state archive entry '" + name + "' holds " +
                               std::to_string(values.size()) +
                               " values, expected one");
    return values[0];
  }

  std::int64_t
  StateArchive::integer(const std::string &name) const
  {
    const auto &values = integers(name);
    if (values.size() != 1)
      throw std::runtime_error("state archive entry '" + name + "' holds " +
                               std::to_string(values.size()) +
                               " values, expected one");
    return values[0];
  }

  bool
  StateArchive::contains(const std::string &name) const
  {
    return real_data.count(name) > 0 || integer_data.count(name) > 0 ||
           text_data.count(name) > 0;
  }

  void
  StateArchive::clear()
  {
    real_data.clear();
    integer_data.clear();
    text_data.clear();
  }

  std::size_t
  StateArchive::n_entries() const
  {
    return real_data.size() + integer_data.size() + text_data.size();
  }

  const std::map<std::string, std::vector<double>> &
  StateArchive::real_entries() const
  {
    return real_data;
  }

  const std::map<std::string, std::vector<std::int64_t>> &
  StateArchive::integer_entries() const
  {
    return integer_data;
  }

  const std::map<std::string, std::string> &
  StateArchive::text_entries() const
  {
    return text_data;
  }
} // namespace sphcast
