#ifndef sphcast_common_state_archive_h
#define sphcast_common_state_archive_h

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace sphcast
{
  /**
   * The complete restartable state of a run as named arrays, independent of
   * any file format: every layer (sph/, fem/, coupling/) writes its state
   * into one and reads it back, so that the same code serves an in-memory
   * snapshot (the implicit coupling's fixed-point iterations go back to the
   * start of the coupling step) and an HDF5 checkpoint on disk (apps/ maps
   * each entry to a dataset; a '/' in a name is a group).
   *
   * Names are hierarchical, "sph/particles/position". Values are stored
   * exactly (doubles bit for bit), so a restart continues bitwise.
   */
  class StateArchive
  {
  public:
    /// Store real values under @p name (replaces an entry of that name).
    void
    put_reals(const std::string &name, std::vector<double> values);

    /// Store integer values under @p name.
    void
    put_integers(const std::string &name, std::vector<std::int64_t> values);

    /// Store a text (a parameter file, a scheme name) under @p name.
    void
    put_text(const std::string &name, std::string text);

    /// Store one real value.
    void
    put_real(const std::string &name, double value);

    /// Store one integer value.
    void
    put_integer(const std::string &name, std::int64_t value);

    /// Real values stored under @p name; throws std::runtime_error naming
    /// the entry when it is missing or holds another type.
    const std::vector<double> &
    reals(const std::string &name) const;

    /// Integer values stored under @p name (throws as reals()).
    const std::vector<std::int64_t> &
    integers(const std::string &name) const;

    /// Text stored under @p name (throws as reals()).
    const std::string &
    text(const std::string &name) const;

    /// The single real value stored under @p name (throws unless exactly
    /// one).
    double
    real(const std::string &name) const;

    /// The single integer value stored under @p name.
    std::int64_t
    integer(const std::string &name) const;

    /// Whether any entry is stored under @p name.
    bool
    contains(const std::string &name) const;

    /// Remove every entry.
    void
    clear();

    /// Number of entries.
    std::size_t
    n_entries() const;

    /// All real entries, by name (for file writers).
    const std::map<std::string, std::vector<double>> &
    real_entries() const;

    /// All integer entries, by name.
    const std::map<std::string, std::vector<std::int64_t>> &
    integer_entries() const;

    /// All text entries, by name.
    const std::map<std::string, std::string> &
    text_entries() const;

  private:
    std::map<std::string, std::vector<double>>       real_data;
    std::map<std::string, std::vector<std::int64_t>> integer_data;
    std::map<std::string, std::string>               text_data;
  };
} // namespace sphcast

#endif
