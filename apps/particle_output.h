#ifndef sphcast_apps_particle_output_h
#define sphcast_apps_particle_output_h

#include <sphcast/sph/particles.h>
#include <string>
#include <utility>
#include <vector>

namespace sphcast
{
  /**
   * ParaView output of the particles: one VTU file per output time (through
   * deal.II's DataOutBase, with each particle a zero-dimensional patch) and a
   * PVD collection that lists them with their times. Fields: velocity [m/s],
   * pressure [Pa], density [kg/m^3], kind, and when the scene has heat,
   * temperature [°C] and solid fraction [-]. Every file is written
   * atomically.
   */
  template <int dim>
  class ParticleOutput
  {
  public:
    /// Write into @p directory, files named `@p stem_NNNNN.vtu` and `@p
    /// stem.pvd`.
    ParticleOutput(const std::string &directory, const std::string &stem);

    /// A further per-particle field: name and one value per particle.
    using Field = std::pair<std::string, std::vector<double>>;

    /**
     * Write the particles at time @p time [s], with @p extra fields (casting
     * outputs); returns the VTU file name.
     */
    std::string
    write(const sph::Particles<dim> &particles,
          double                     time,
          const std::vector<Field>  &extra = {});

    /// Number of files written.
    unsigned int
    n_outputs() const
    {
      return static_cast<unsigned int>(records.size());
    }

    /// (time [s], VTU file name) of every file written, in order.
    const std::vector<std::pair<double, std::string>> &
    collection() const
    {
      return records;
    }

    /**
     * Continue a series (restart): take @p written as the files written so
     * far and rewrite the PVD collection with them, so that entries a
     * killed run added after its checkpoint vanish; the next write() gets
     * the next number.
     */
    void
    restore_collection(std::vector<std::pair<double, std::string>> written);

  private:
    std::string                                 directory;
    std::string                                 stem;
    std::vector<std::pair<double, std::string>> records;
  };
} // namespace sphcast

#endif
