#include <cstdio>
#include <fcntl.h>
#include <fstream>
#include <sphcast/common/atomic_file.h>
#include <stdexcept>
#include <unistd.h>

namespace sphcast
{
  std::string
  temporary_name_for(const std::string &path)
  {
    // The process id keeps two runs writing the same directory apart.
    return path + ".tmp." + std::to_string(::getpid());
  }

  void
  commit_file(const std::string &tmp_path, const std::string &path)
  {
    // fsync before rename: otherwise a crash can leave a renamed empty file.
    const int fd = ::open(tmp_path.c_str(), O_RDONLY);
    if (fd >= 0)
      {
        ::fsync(fd);
        ::close(fd);
      }
    if (std::rename(tmp_path.c_str(), path.c_str()) != 0)
      {
        std::remove(tmp_path.c_str());
        throw std::runtime_error("cannot rename " + tmp_path + " to " + path);
      }
  }

  void
  write_file_atomically(const std::string                         &path,
                        const std::function<void(std::ostream &)> &writer)
  {
    const std::string tmp = temporary_name_for(path);
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out)
        throw std::runtime_error("cannot open " + tmp + " for writing");
      writer(out);
      out.flush();
      if (!out)
        {
          out.close();
          std::remove(tmp.c_str());
          throw std::runtime_error("cannot write " + tmp);
        }
    }
    commit_file(tmp, path);
  }
} // namespace sphcast
