#ifndef sphcast_sph_vec_h
#define sphcast_sph_vec_h

#include <array>
#include <cmath>
#include <cstddef>

namespace sphcast
{
  namespace sph
  {
    /**
     * A point or vector in `dim` space dimensions [m, m/s, m/s^2 ...].
     *
     * A plain aggregate of `dim` doubles rather than an Eigen type, so that its
     * layout and alignment do not depend on the instruction set a translation
     * unit was compiled for (sph/ is built with -march=native, the rest of
     * sphcast with deal.II's flags) and particle arrays can cross that line.
     */
    template <int dim>
    struct Vec
    {
      std::array<double, dim> x{};

      /// Component @p i.
      double &
      operator[](const std::size_t i)
      {
        return x[i];
      }

      /// Component @p i.
      double
      operator[](const std::size_t i) const
      {
        return x[i];
      }

      Vec &
      operator+=(const Vec &o)
      {
        for (int d = 0; d < dim; ++d)
          x[d] += o.x[d];
        return *this;
      }

      Vec &
      operator-=(const Vec &o)
      {
        for (int d = 0; d < dim; ++d)
          x[d] -= o.x[d];
        return *this;
      }

      Vec &
      operator*=(const double s)
      {
        for (int d = 0; d < dim; ++d)
          x[d] *= s;
        return *this;
      }
    };

    template <int dim>
    inline Vec<dim>
    operator+(Vec<dim> a, const Vec<dim> &b)
    {
      return a += b;
    }

    template <int dim>
    inline Vec<dim>
    operator-(Vec<dim> a, const Vec<dim> &b)
    {
      return a -= b;
    }

    template <int dim>
    inline Vec<dim>
    operator-(Vec<dim> a)
    {
      return a *= -1.;
    }

    template <int dim>
    inline Vec<dim>
    operator*(const double s, Vec<dim> a)
    {
      return a *= s;
    }

    template <int dim>
    inline Vec<dim>
    operator*(Vec<dim> a, const double s)
    {
      return a *= s;
    }

    /// Scalar product.
    template <int dim>
    inline double
    dot(const Vec<dim> &a, const Vec<dim> &b)
    {
      double s = 0;
      for (int d = 0; d < dim; ++d)
        s += a.x[d] * b.x[d];
      return s;
    }

    /// Squared Euclidean norm.
    template <int dim>
    inline double
    norm_square(const Vec<dim> &a)
    {
      return dot(a, a);
    }

    /// Euclidean norm.
    template <int dim>
    inline double
    norm(const Vec<dim> &a)
    {
      return std::sqrt(dot(a, a));
    }
  } // namespace sph
} // namespace sphcast

#endif
