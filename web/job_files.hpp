// Reading a job's files for the API and the pages without following links or blocking: a job
// directory that is a symlink (jobs/<key> -> ..) served api-token, the page listed symlinked and
// hard-linked files (../../api-token, settler.db, /etc/passwd) with their resolved sizes, and a
// FIFO named observables.csv held every server thread (issue 38). Only regular files with one
// link, in a job directory that is a real directory, opened O_NOFOLLOW | O_NONBLOCK.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>

namespace settler::web {

// state/jobs/<key>, if it and state/jobs are directories and neither is a symbolic link.
std::optional<std::filesystem::path> real_job_directory(const std::filesystem::path& state,
                                                        const std::string& key);
// The job directory to read from: the real one, or else a path that cannot exist, so that
// nothing behind a link is read and every file of it is simply missing (issue 38).
std::filesystem::path readable_job_directory(const std::filesystem::path& state,
                                             const std::string& key);

// A regular file with one link, by lstat (not following a link at the last component).
bool plain_file(const std::filesystem::path& p);

// Such a file opened for reading without following a link or blocking, checked again on the
// descriptor: the descriptor and its size, or nothing. The caller closes it.
std::optional<std::pair<int, std::uint64_t>> open_plain_file(const std::filesystem::path& p);

// The contents of such a file, opened without following a link or blocking, and checked again
// on the descriptor; nothing if it is not one, cannot be read, or is larger than max_bytes.
std::optional<std::string> read_plain_file(const std::filesystem::path& p,
                                           std::size_t max_bytes = 64u << 20);

}  // namespace settler::web
