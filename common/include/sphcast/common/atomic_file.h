#ifndef sphcast_common_atomic_file_h
#define sphcast_common_atomic_file_h

#include <functional>
#include <ostream>
#include <string>

namespace sphcast
{
  /**
   * Write @p path atomically: @p writer fills a temporary file beside it,
   * which is flushed to disk and renamed over @p path. A run killed at any
   * moment leaves either the old file or the new one, never half of one.
   *
   * Throws std::runtime_error when the file cannot be written.
   */
  void
  write_file_atomically(const std::string                         &path,
                        const std::function<void(std::ostream &)> &writer);

  /**
   * Atomically replace @p path by an existing, complete file @p tmp_path
   * (same file system): for writers that insist on their own file names.
   */
  void
  commit_file(const std::string &tmp_path, const std::string &path);

  /// A temporary name beside @p path that commit_file() can rename.
  std::string
  temporary_name_for(const std::string &path);
} // namespace sphcast

#endif
