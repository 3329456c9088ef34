#ifndef sphcast_apps_checkpoint_file_h
#define sphcast_apps_checkpoint_file_h

#include <sphcast/common/state_archive.h>
#include <string>

namespace sphcast
{
  /**
   * A StateArchive as an HDF5 file: every entry one dataset, a '/' in its
   * name a group ("sph/particles/position" is the dataset `position` in the
   * group `/sph/particles`). Reals are IEEE 64-bit little-endian datasets,
   * integers signed 64-bit ones (both one-dimensional, possibly empty),
   * texts scalar fixed-length strings; h5dump and h5py read them as they
   * are. Values round-trip bit for bit.
   *
   * The file is written to a temporary name beside @p path, flushed to disk
   * and renamed over it: a run killed while writing leaves the previous
   * file intact. Throws std::runtime_error naming the file and the entry
   * when HDF5 fails.
   */
  void
  write_state_file(const std::string &path, const StateArchive &archive);

  /// Read a file written by write_state_file(); throws std::runtime_error
  /// for a missing, unreadable or foreign file.
  StateArchive
  read_state_file(const std::string &path);
} // namespace sphcast

#endif
