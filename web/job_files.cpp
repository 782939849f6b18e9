// Safe reads of a job's files (see job_files.hpp).
#include "job_files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace settler::web {

namespace fs = std::filesystem;

namespace {

bool real_directory(const fs::path& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool plain(const struct stat& st) {
  return S_ISREG(st.st_mode) && st.st_nlink == 1;
}

}  // namespace

std::optional<fs::path> real_job_directory(const fs::path& state, const std::string& key) {
  const fs::path jobs = state / "jobs", dir = jobs / key;
  if (key.empty() || key.find('/') != std::string::npos || key == "." || key == "..")
    return std::nullopt;
  if (!real_directory(jobs) || !real_directory(dir)) return std::nullopt;
  return dir;
}

fs::path readable_job_directory(const fs::path& state, const std::string& key) {
  return real_job_directory(state, key).value_or(state / "jobs" / (key + ".not-a-directory"));
}

bool plain_file(const fs::path& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 && plain(st);
}

std::optional<std::pair<int, std::uint64_t>> open_plain_file(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !plain(st)) {
    ::close(fd);
    return std::nullopt;
  }
  return std::pair{fd, std::uint64_t(st.st_size)};
}

std::optional<std::string> read_plain_file(const fs::path& p, std::size_t max_bytes) {
  const auto file = open_plain_file(p);
  if (!file) return std::nullopt;
  const auto [fd, bytes] = *file;
  std::optional<std::string> out;
  if (bytes <= max_bytes) {
    std::string text(bytes, '\0');
    std::size_t got = 0;
    while (got < text.size()) {
      const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
      if (n <= 0) break;
      got += std::size_t(n);
    }
    text.resize(got);
    out = std::move(text);
  }
  ::close(fd);
  return out;
}

}  // namespace settler::web
