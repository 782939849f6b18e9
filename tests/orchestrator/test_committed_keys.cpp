// Job identity is frozen: every row committed under docs/results (the exports and the
// superseded ones) must read back to the very params and key it was stored with. A change to
// the knob model that moved one key would make the daemon run a stored point again and the
// comparison lose its rows (issue 39).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sweep.hpp"

using nlohmann::json;

TEST(CommittedKeys, EveryCommittedRowReadsBackToItsParamsAndKey) {
  int rows = 0;
  for (const auto& e :
       std::filesystem::recursive_directory_iterator(SETTLER_SOURCE_DIR "/docs/results")) {
    if (e.path().extension() != ".json") continue;
    std::ifstream in(e.path());
    const json doc = json::parse(in, nullptr, false);
    const json* list = doc.is_array() ? &doc : doc.contains("rows") ? &doc["rows"] : nullptr;
    if (!list || !list->is_array()) continue;
    for (const auto& r : *list) {
      if (!r.is_object() || !r.contains("params") || !r.contains("key")) continue;
      const std::string stored = r["params"].dump();  // canonical: keys sorted
      const auto spec = settler::orchestrator::job_from_params(stored);
      EXPECT_EQ(spec.params(), stored) << e.path() << " job " << r.value("job", 0);
      EXPECT_EQ(spec.key(), r["key"].get<std::string>())
          << e.path() << " job " << r.value("job", 0);
      ++rows;
    }
  }
  EXPECT_GE(rows, 49);  // the 49 rows committed when this test was written
}
