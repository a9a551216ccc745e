#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace drumdem {

namespace {
bool write_all(int fd, std::string_view contents) {
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  return true;
}
}  // namespace

void write_file_atomically(const std::filesystem::path& target, std::string_view contents) {
  const std::filesystem::path temporary = target.string() + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw WriteError("cannot create " + temporary.string() + ": " + std::strerror(errno));
  auto fail = [&](const std::string& what) {
    const std::string why = std::strerror(errno);
    ::unlink(temporary.c_str());
    return WriteError(what + ": " + why);
  };
  if (!write_all(fd, contents)) {
    const int saved = errno;
    ::close(fd);
    errno = saved;
    throw fail("cannot write " + temporary.string());
  }
  if (::fsync(fd) != 0) {
    const int saved = errno;
    ::close(fd);
    errno = saved;
    throw fail("cannot flush " + temporary.string());
  }
  if (::close(fd) != 0) throw fail("cannot flush " + temporary.string());
  if (::rename(temporary.c_str(), target.c_str()) != 0)
    throw fail("cannot rename " + temporary.string() + " to " + target.string());
  // The rename itself reaches the disk only when the directory is flushed too.
  const std::filesystem::path parent = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  const int dir = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

bool overwrite_in_place(const std::filesystem::path& target, std::string_view contents) noexcept {
  const int fd = ::open(target.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = write_all(fd, contents) && ::fsync(fd) == 0;
  return ::close(fd) == 0 && ok;
}

}  // namespace drumdem
