// The paper's diagram as data (issue 17, schema/reference/paper-diagram.json): it parses, every
// entry names its source (section, figures, the sentence) and how certain it is, and allows only
// labels that exist, at a Table 1 I*, over a sensible Re.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

using nlohmann::json;

TEST(PaperReference, EveryEntryNamesItsSourceAndAllowsOnlyRealLabels) {
  std::ifstream in(SETTLER_SOURCE_DIR "/schema/reference/paper-diagram.json");
  ASSERT_TRUE(in) << "schema/reference/paper-diagram.json is missing";
  const json doc = json::parse(in);
  EXPECT_EQ(doc["settler_reference"], 1);
  std::set<double> table1;
  for (double i : doc["istar_table1"]) table1.insert(i);
  EXPECT_EQ(table1, (std::set<double>{5.97e-3, 2.86e-2, 6.88e-2, 1.37e-1}));
  const std::set<std::string> certainties = {"stated", "experiment", "region"};
  const std::set<std::string> regimes = {"enduring", "multiple", "single", "none"};
  std::set<std::string> ids;
  int points = 0, ranges = 0;
  for (const auto& e : doc["entries"]) {
    const std::string id = e.at("id");
    EXPECT_TRUE(ids.insert(id).second) << id << " twice";
    EXPECT_TRUE(table1.count(e.at("istar").get<double>())) << id;
    EXPECT_TRUE(certainties.count(e.at("certainty").get<std::string>())) << id;
    const auto& s = e.at("source");
    EXPECT_FALSE(s.at("section").get<std::string>().empty()) << id;
    EXPECT_FALSE(s.at("figures").empty()) << id;
    EXPECT_GT(s.at("sentence").get<std::string>().size(), 20u) << id;
    EXPECT_FALSE(e.at("re_basis").get<std::string>().empty()) << id;
    for (int p : e.at("patterns")) EXPECT_TRUE(p >= 1 && p <= 10) << id;
    for (const std::string r : e.at("contact_regimes")) EXPECT_TRUE(regimes.count(r)) << id;
    EXPECT_FALSE(e["patterns"].empty() && e["contact_regimes"].empty())
        << id << " compares nothing";
    const auto theta = e.at("theta0");
    EXPECT_LE(theta.at(0).get<double>(), theta.at(1).get<double>()) << id;
    if (e.at("kind") == "point") {
      ++points;
      EXPECT_GT(e.at("re").get<double>(), 1) << id;
    } else {
      ASSERT_EQ(e.at("kind"), "range") << id;
      ++ranges;
      EXPECT_LT(e.at("re_from").get<double>(), e.at("re_to").get<double>()) << id;
    }
    // A converted Re says what was stated and why.
    if (e.contains("re_stated")) {
      EXPECT_NE(e.value("note", "").find("d_c"), std::string::npos) << id;
    }
  }
  EXPECT_GE(points, 4);  // the highlighted points at least
  EXPECT_GE(ranges, 5);
  for (const char* must : {"fig12", "fig14", "fig15", "fig16", "brosse-ern-255"})
    EXPECT_TRUE(ids.count(must)) << must;
}
