// Atomic writes (issue 18's one helper for the nine write-then-rename sites): a reader sees the
// old file or the new one, a failed writer leaves the old one and no temporary, and the errors
// name the file.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/atomic_file.hpp"

using namespace settler;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("settler-test-atomic-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(AtomicFile, ReplacesWholeWithTheGivenPermissionsAndLeavesNoTemporary) {
  const auto d = scratch("replace");
  io::write_atomically(d / "a.json", "old\n");
  io::write_atomically(d / "a.json", "new\n", fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(slurp(d / "a.json"), "new\n");
  EXPECT_FALSE(fs::exists(io::temporary_for(d / "a.json")));
  struct stat st {};
  ASSERT_EQ(::stat((d / "a.json").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
}

TEST(AtomicFile, AWriterThatThrowsLeavesTheOldFileAndNoTemporary) {
  const auto d = scratch("throws");
  io::write_atomically(d / "c.h5", "old");
  EXPECT_THROW(io::write_atomically(d / "c.h5",
                                    [](const fs::path& tmp) {
                                      std::ofstream(tmp) << "half";
                                      throw std::runtime_error("disk full, say");
                                    }),
               std::runtime_error);
  EXPECT_EQ(slurp(d / "c.h5"), "old");
  EXPECT_FALSE(fs::exists(io::temporary_for(d / "c.h5")));
}

TEST(AtomicFile, AnUnwritablePlaceIsAnErrorNamingTheFile) {
  const auto d = scratch("unwritable");
  try {
    io::write_atomically(d / "no" / "such" / "dir.json", "x");
    ADD_FAILURE() << "written";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("dir.json.tmp"), std::string::npos) << e.what();
  }
  // A writer that produced nothing: the sync of the missing temporary fails, nothing is moved.
  EXPECT_THROW(io::write_atomically(d / "e.h5", [](const fs::path&) {}), std::runtime_error);
  EXPECT_FALSE(fs::exists(d / "e.h5"));
}
