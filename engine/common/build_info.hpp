// Which code made a result: the version and the git commit the library was built from
// (`git describe --always --dirty`, refreshed at every build; "unknown" outside a git
// checkout). result.json carries both, so an exported row names the code behind it.
#pragma once

#include <string_view>

namespace settler {

const char* build_version();  // "0.1.0"
const char* build_commit();   // e.g. "676be9e1c2ab", "676be9e1c2ab-dirty", "unknown"

// Whether code named by `commit` can be checked out and rebuilt: not when it was built from a
// tree with uncommitted changes ("-dirty") or outside a checkout ("unknown"). A result from such
// a build is marked wherever it is shown (issue 40).
inline bool rebuildable_commit(std::string_view commit) {
  constexpr std::string_view dirty = "-dirty";
  return !commit.empty() && commit != "unknown" &&
         !(commit.size() >= dirty.size() && commit.substr(commit.size() - dirty.size()) == dirty);
}

}  // namespace settler
