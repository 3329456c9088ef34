#ifndef sphcast_sph_state_io_h
#define sphcast_sph_state_io_h

#include <cstdint>
#include <sphcast/common/state_archive.h>
#include <sphcast/sph/vec.h>
#include <stdexcept>
#include <string>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    /**
     * Helpers that put the typed arrays of the SPH layer into a
     * StateArchive and back: vectors flattened component by component,
     * small integer types widened to 64 bits. Doubles are copied, never
     * converted, so a restored state continues bitwise.
     */
    namespace state_io
    {
      /// Store @p v (n vectors) as n * dim reals under @p name.
      template <int dim>
      inline void
      put_vecs(StateArchive                &a,
               const std::string           &name,
               const std::vector<Vec<dim>> &v)
      {
        std::vector<double> flat(v.size() * dim);
        for (std::size_t i = 0; i < v.size(); ++i)
          for (int d = 0; d < dim; ++d)
            flat[i * dim + d] = v[i][d];
        a.put_reals(name, std::move(flat));
      }

      /// The vectors stored by put_vecs() under @p name.
      template <int dim>
      inline std::vector<Vec<dim>>
      get_vecs(const StateArchive &a, const std::string &name)
      {
        const std::vector<double> &flat = a.reals(name);
        if (flat.size() % dim != 0)
          throw std::runtime_error("state entry '" + name +
                                   "' is not a list of " + std::to_string(dim) +
                                   "-vectors");
        std::vector<Vec<dim>> v(flat.size() / dim);
        for (std::size_t i = 0; i < v.size(); ++i)
          for (int d = 0; d < dim; ++d)
            v[i][d] = flat[i * dim + d];
        return v;
      }

      /// Store integers of any integral (or enum) type under @p name.
      template <typename T>
      inline void
      put_ints(StateArchive         &a,
               const std::string    &name,
               const std::vector<T> &v)
      {
        std::vector<std::int64_t> wide(v.size());
        for (std::size_t i = 0; i < v.size(); ++i)
          wide[i] = static_cast<std::int64_t>(v[i]);
        a.put_integers(name, std::move(wide));
      }

      /// The integers stored by put_ints() under @p name, as T.
      template <typename T>
      inline std::vector<T>
      get_ints(const StateArchive &a, const std::string &name)
      {
        const std::vector<std::int64_t> &wide = a.integers(name);
        std::vector<T>                   v(wide.size());
        for (std::size_t i = 0; i < v.size(); ++i)
          v[i] = static_cast<T>(wide[i]);
        return v;
      }

      /// Throw unless the array @p name holds @p n entries (a state of
      /// another scene).
      inline void
      check_size(const std::string &name,
                 const std::size_t  size,
                 const std::size_t  n)
      {
        if (size != n)
          throw std::runtime_error("state entry '" + name + "' holds " +
                                   std::to_string(size) + " values, " +
                                   std::to_string(n) + " expected");
      }
    } // namespace state_io
  }   // namespace sph
} // namespace sphcast

#endif
