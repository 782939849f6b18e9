// Files that no reader, and no crash, sees half-written: the content goes to PATH.tmp, is synced
// to the disk, and the temporary is renamed over PATH (then the directory is synced), so PATH is
// always the old file or the new one. Every writer of a result, checkpoint, trajectory, index,
// scene, export or token goes through here; listings skip *.tmp.
#pragma once

#include <filesystem>
#include <functional>
#include <string_view>

namespace settler::io {

std::filesystem::path temporary_for(const std::filesystem::path& path);  // PATH.tmp

// `bytes` as PATH, created with permissions `mode` (the umask does not widen or narrow them).
void write_atomically(const std::filesystem::path& path, std::string_view bytes,
                      std::filesystem::perms mode = std::filesystem::perms::owner_read |
                                                    std::filesystem::perms::owner_write |
                                                    std::filesystem::perms::group_read |
                                                    std::filesystem::perms::others_read);

// For writers that open the file themselves (HDF5): `write` fills the temporary it is given;
// then it is synced and renamed over PATH. If `write` throws, PATH is untouched and the
// temporary removed.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path& tmp)>& write);

}  // namespace settler::io
