#include "contactcal/data/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "contactcal/contact/error.h"

namespace contactcal {

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path target = path.empty() ? path : std::filesystem::absolute(path);
  const std::filesystem::path directory = target.parent_path();
  std::string temporary_name = target.filename().string();
  temporary_name.insert(0, 1, '.');
  temporary_name.append(".tmp-XXXXXX");
  std::string pattern = (directory / temporary_name).string();
  const int fd = mkstemp(pattern.data());
  if (fd < 0)
    throw Error("cannot write " + path.string() + ": " + std::strerror(errno) +
                " (is the directory there and writable?)");
  const char* data = content.data();
  std::size_t remaining = content.size();
  while (remaining > 0) {
    const ssize_t written = ::write(fd, data, remaining);
    if (written < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      std::remove(pattern.c_str());
      throw Error("cannot write " + path.string() + ": " + reason + "; the previous file is kept");
    }
    data += written;
    remaining -= static_cast<std::size_t>(written);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(pattern.c_str());
    throw Error("cannot write " + path.string() + ": " + reason + "; the previous file is kept");
  }
  ::chmod(pattern.c_str(), 0644);
  if (std::rename(pattern.c_str(), target.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(pattern.c_str());
    throw Error("cannot write " + path.string() + ": " + reason + "; the previous file is kept");
  }
}

}  // namespace contactcal
