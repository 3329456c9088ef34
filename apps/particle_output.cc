#include "particle_output.h"

#include <cstdio>
#include <deal.II/base/data_out_base.h>
#include <filesystem>
#include <sphcast/common/atomic_file.h>
#include <sphcast/common/units.h>

namespace sphcast
{
  template <int dim>
  ParticleOutput<dim>::ParticleOutput(const std::string &directory,
                                      const std::string &stem)
    : directory(directory)
    , stem(stem)
  {}

  template <int dim>
  std::string
  ParticleOutput<dim>::write(const sph::Particles<dim> &p,
                             const double               time,
                             const std::vector<Field>  &extra)
  {
    using namespace dealii;
    const bool heat  = p.heat_enabled;
    const bool solid = p.solidification_enabled;

    std::vector<std::string> names;
    for (int d = 0; d < dim; ++d)
      names.emplace_back("velocity");
    names.emplace_back("pressure");
    names.emplace_back("density");
    names.emplace_back("kind");
    if (heat)
      names.emplace_back("temperature_C");
    if (solid)
      names.emplace_back("solid_fraction");
    for (const auto &f : extra)
      names.push_back(f.first);
    const unsigned int n_fields = names.size();

    std::vector<DataOutBase::Patch<0, dim>> patches(p.n_particles());
    for (std::size_t i = 0; i < p.n_particles(); ++i)
      {
        auto &patch = patches[i];
        for (int d = 0; d < dim; ++d)
          patch.vertices[0][d] = p.position[i][d];
        patch.patch_index = i;
        patch.data.reinit(n_fields, 1);
        unsigned int c = 0;
        for (int d = 0; d < dim; ++d)
          patch.data(c++, 0) = p.velocity[i][d];
        patch.data(c++, 0) = p.pressure[i];
        patch.data(c++, 0) = p.density[i];
        patch.data(c++, 0) = static_cast<double>(p.kind[i]);
        if (heat)
          patch.data(c++, 0) = kelvin_to_celsius(p.temperature[i]);
        if (solid)
          patch.data(c++, 0) = p.solid_fraction[i];
        for (const auto &f : extra)
          patch.data(c++, 0) = f.second[i];
      }

    std::vector<
      std::tuple<unsigned int,
                 unsigned int,
                 std::string,
                 DataComponentInterpretation::DataComponentInterpretation>>
      vectors;
    vectors.emplace_back(
      0,
      dim - 1,
      "velocity",
      DataComponentInterpretation::component_is_part_of_vector);

    char number[16];
    std::snprintf(number, sizeof(number), "%05u", n_outputs());
    const std::string name = stem + "_" + number + ".vtu";
    const std::string path = (std::filesystem::path(directory) / name).string();
    DataOutBase::VtkFlags flags(time);
    flags.compression_level = DataOutBase::VtkFlags::best_speed;
    write_file_atomically(path, [&](std::ostream &out) {
      DataOutBase::write_vtu(patches, names, vectors, flags, out);
    });

    records.emplace_back(time, name);
    write_file_atomically(
      (std::filesystem::path(directory) / (stem + ".pvd")).string(),
      [this](std::ostream &out) {
        DataOutBase::write_pvd_record(out, records);
      });
    return name;
  }

  template <int dim>
  void
  ParticleOutput<dim>::restore_collection(
    std::vector<std::pair<double, std::string>> written)
  {
    records = std::move(written);
    write_file_atomically(
      (std::filesystem::path(directory) / (stem + ".pvd")).string(),
      [this](std::ostream &out) {
        dealii::DataOutBase::write_pvd_record(out, records);
      });
  }

  template class ParticleOutput<2>;
  template class ParticleOutput<3>;
} // namespace sphcast
