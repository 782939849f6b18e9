// Write to PATH.tmp, sync, rename (see atomic_file.hpp).
#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace settler::io {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const char* what, const fs::path& p, int err) {
  throw std::runtime_error(fmt::format("cannot {} {}: {}", what, p.string(), std::strerror(err)));
}

void sync_file(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail("open", p, errno);
  const int rc = ::fsync(fd), err = errno;
  ::close(fd);
  if (rc != 0) fail("sync", p, err);
}

void replace(const fs::path& tmp, const fs::path& path) {
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail("move the new file over", path, err);
  }
  // The rename itself reaches the disk with the directory (best effort: some file systems
  // refuse to sync a directory, and the file is safe either way).
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

fs::path temporary_for(const fs::path& path) {
  return path.string() + ".tmp";
}

void write_atomically(const fs::path& path, std::string_view bytes, fs::perms mode) {
  const fs::path tmp = temporary_for(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) fail("create", tmp, errno);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      ::unlink(tmp.c_str());
      fail("write", tmp, err);
    }
    done += std::size_t(n);
  }
  const bool ok = ::fchmod(fd, mode_t(mode)) == 0 && ::fsync(fd) == 0;
  const int err = errno;
  if (::close(fd) != 0 || !ok) {
    ::unlink(tmp.c_str());
    fail("write", tmp, ok ? errno : err);
  }
  replace(tmp, path);
}

void write_atomically(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  const fs::path tmp = temporary_for(path);
  try {
    write(tmp);
    sync_file(tmp);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  replace(tmp, path);
}

}  // namespace settler::io
