// Which code made a result: the version and the git commit the library was built from
// (`git describe --always --dirty`, refreshed at every build; "unknown" outside a git
// checkout). result.json carries both, so an exported row names the code behind it.
#pragma once

namespace settler {

const char* build_version();  // "0.1.0"
const char* build_commit();   // e.g. "676be9e1c2ab", "676be9e1c2ab-dirty", "unknown"

}  // namespace settler
