#include "checkpoint_file.h"

#include <cstdio>
#include <hdf5.h>
#include <sphcast/common/atomic_file.h>
#include <stdexcept>
#include <vector>

namespace sphcast
{
  namespace
  {
    /// The attribute on the root group that marks a sphcast state file.
    const char *const format_attribute = "sphcast_state_archive";
    const char *const format_version   = "1";

    /// An HDF5 identifier closed on scope exit.
    class Handle
    {
    public:
      Handle(const hid_t id, herr_t (*close)(hid_t))
        : id(id)
        , close(close)
      {}
      ~Handle()
      {
        if (id >= 0)
          close(id);
      }
      Handle(const Handle &) = delete;
      Handle &
      operator=(const Handle &) = delete;
      operator hid_t() const
      {
        return id;
      }
      bool
      valid() const
      {
        return id >= 0;
      }

    private:
      hid_t id;
      herr_t (*close)(hid_t);
    };

    void
    check(const bool ok, const std::string &file, const std::string &what)
    {
      if (!ok)
        throw std::runtime_error("HDF5 file " + file + ": cannot " + what);
    }

    /// HDF5 prints its error stack by default; sphcast reports one line.
    void
    silence_hdf5()
    {
      H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }

    template <typename T>
    void
    write_array(const hid_t           file,
                const hid_t           link_properties,
                const std::string    &name,
                const std::vector<T> &values,
                const hid_t           file_type,
                const hid_t           memory_type,
                const std::string    &path)
    {
      const hsize_t n = values.size();
      Handle        space(H5Screate_simple(1, &n, nullptr), H5Sclose);
      check(space.valid(), path, "create the dataspace of " + name);
      Handle set(H5Dcreate2(file,
                            name.c_str(),
                            file_type,
                            space,
                            link_properties,
                            H5P_DEFAULT,
                            H5P_DEFAULT),
                 H5Dclose);
      check(set.valid(), path, "create the dataset " + name);
      if (n > 0)
        check(H5Dwrite(set,
                       memory_type,
                       H5S_ALL,
                       H5S_ALL,
                       H5P_DEFAULT,
                       values.data()) >= 0,
              path,
              "write the dataset " + name);
    }

    /// Read all of the dataset @p set as @p memory_type into @p buffer;
    /// a failure names the dataset @p name of the file @p path.
    void
    read_dataset(const hid_t        set,
                 const hid_t        memory_type,
                 void              *buffer,
                 const std::string &path,
                 const std::string &name)
    {
      check(H5Dread(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer) >=
              0,
            path,
            "read " + name);
    }

    /// The @p n values of the one-dimensional dataset @p set, read as
    /// @p memory_type (see read_dataset()).
    template <typename T>
    std::vector<T>
    read_array(const hid_t        set,
               const hid_t        memory_type,
               const hsize_t      n,
               const std::string &path,
               const std::string &name)
    {
      std::vector<T> v(n);
      if (n > 0)
        read_dataset(set, memory_type, v.data(), path, name);
      return v;
    }

    struct ReadContext
    {
      std::string   path;
      StateArchive *archive;
      std::string   error;
    };

    herr_t
    read_object(const hid_t root,
                const char *name,
                const H5L_info_t *,
                void *data)
    {
      ReadContext &c = *static_cast<ReadContext *>(data);
      try
        {
          Handle object(H5Oopen(root, name, H5P_DEFAULT), H5Oclose);
          check(object.valid(), c.path, std::string("open ") + name);
          if (H5Iget_type(object) != H5I_DATASET)
            return 0;
          Handle type(H5Dget_type(object), H5Tclose);
          Handle space(H5Dget_space(object), H5Sclose);
          check(type.valid() && space.valid(),
                c.path,
                std::string("read the type of ") + name);
          const H5T_class_t type_class = H5Tget_class(type);
          if (type_class == H5T_STRING)
            {
              const std::size_t size = H5Tget_size(type);
              Handle            memory(H5Tcopy(H5T_C_S1), H5Tclose);
              H5Tset_size(memory, size);
              H5Tset_strpad(memory, H5T_STR_NULLTERM);
              std::vector<char> buffer(size + 1, '\0');
              read_dataset(object, memory, buffer.data(), c.path, name);
              // Written with one terminating NUL after the text, which may
              // itself hold NULs.
              c.archive->put_text(name,
                                  std::string(buffer.data(),
                                              size > 0 ? size - 1 : 0));
              return 0;
            }
          check(H5Sget_simple_extent_ndims(space) == 1,
                c.path,
                std::string("read ") + name + ": not one-dimensional");
          hsize_t n = 0;
          H5Sget_simple_extent_dims(space, &n, nullptr);
          if (type_class == H5T_FLOAT)
            c.archive->put_reals(
              name,
              read_array<double>(object, H5T_NATIVE_DOUBLE, n, c.path, name));
          else if (type_class == H5T_INTEGER)
            c.archive->put_integers(name,
                                    read_array<std::int64_t>(object,
                                                             H5T_NATIVE_INT64,
                                                             n,
                                                             c.path,
                                                             name));
          else
            throw std::runtime_error("HDF5 file " + c.path + ": dataset " +
                                     name + " is of an unknown type");
        }
      catch (const std::exception &e)
        {
          c.error = e.what();
          return -1;
        }
      return 0;
    }
  } // namespace

  void
  write_state_file(const std::string &path, const StateArchive &archive)
  {
    silence_hdf5();
    const std::string tmp = temporary_name_for(path);
    try
      {
        Handle file(
          H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
          H5Fclose);
        check(file.valid(), tmp, "create it");
        Handle links(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
        check(links.valid() && H5Pset_create_intermediate_group(links, 1) >= 0,
              tmp,
              "set up group creation");
        {
          Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
          H5Tset_size(type, 2);
          H5Tset_strpad(type, H5T_STR_NULLTERM);
          Handle space(H5Screate(H5S_SCALAR), H5Sclose);
          Handle attribute(
            H5Acreate2(
              file, format_attribute, type, space, H5P_DEFAULT, H5P_DEFAULT),
            H5Aclose);
          check(attribute.valid() &&
                  H5Awrite(attribute, type, format_version) >= 0,
                tmp,
                "write its format attribute");
        }
        for (const auto &[name, values] : archive.real_entries())
          write_array(
            file, links, name, values, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, tmp);
        for (const auto &[name, values] : archive.integer_entries())
          write_array(
            file, links, name, values, H5T_STD_I64LE, H5T_NATIVE_INT64, tmp);
        for (const auto &[name, text] : archive.text_entries())
          {
            // One NUL after the text: HDF5 has no zero-length strings.
            Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
            H5Tset_size(type, text.size() + 1);
            H5Tset_strpad(type, H5T_STR_NULLTERM);
            Handle space(H5Screate(H5S_SCALAR), H5Sclose);
            Handle set(H5Dcreate2(file,
                                  name.c_str(),
                                  type,
                                  space,
                                  links,
                                  H5P_DEFAULT,
                                  H5P_DEFAULT),
                       H5Dclose);
            check(set.valid(), tmp, "create the dataset " + name);
            std::vector<char> buffer(text.begin(), text.end());
            buffer.push_back('\0');
            check(H5Dwrite(
                    set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) >=
                    0,
                  tmp,
                  "write the dataset " + name);
          }
        check(H5Fflush(file, H5F_SCOPE_GLOBAL) >= 0, tmp, "flush it");
      }
    catch (...)
      {
        std::remove(tmp.c_str());
        throw;
      }
    // fsync, then rename over the previous file.
    commit_file(tmp, path);
  }

  StateArchive
  read_state_file(const std::string &path)
  {
    silence_hdf5();
    Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    check(file.valid(), path, "open it");
    check(H5Aexists(file, format_attribute) > 0,
          path,
          "read it as a sphcast state file (no format attribute)");
    StateArchive archive;
    ReadContext  context{path, &archive, ""};
    if (H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, read_object, &context) < 0)
      throw std::runtime_error(context.error.empty() ?
                                 "HDF5 file " + path + ": cannot read it" :
                                 context.error);
    return archive;
  }
} // namespace sphcast
