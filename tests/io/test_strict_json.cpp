// Strict JSON reading: what nlohmann's parser let through (a repeated key, the last winning)
// is refused naming its path, and so are numbers past double's range and invalid UTF-8;
// anything else reads exactly as nlohmann reads it.
#include <gtest/gtest.h>

#include "io/strict_json.hpp"

using settler::io::JsonDocumentError;
using settler::io::parse_strict_json;

namespace {

std::string field_of(const std::string& text) {
  try {
    parse_strict_json(text);
  } catch (const JsonDocumentError& e) {
    return e.field;
  }
  return "(accepted)";
}

}  // namespace

TEST(StrictJson, ARepeatedKeyIsRefusedNamingItsPath) {
  EXPECT_EQ(field_of(R"({"re": [50], "re": [500]})"), "re");
  EXPECT_EQ(field_of(R"({"a": {"b": [1, 2, {"c": 1, "c": 2}]}})"), "a.b[2].c");
  EXPECT_EQ(field_of(R"([{"x": 1}, {"x": 1, "y": 2, "x": 3}])"), "[1].x");
  // The same key in different objects is fine.
  EXPECT_EQ(field_of(R"({"a": {"x": 1}, "b": {"x": 1}, "x": [{"x": 2}]})"), "(accepted)");
}

TEST(StrictJson, NumbersPastDoubleAndInvalidUtf8NameWhereTheyAre) {
  EXPECT_EQ(field_of(R"({"fidelity": {"deq": 1e999}})"), "fidelity.deq");
  EXPECT_EQ(field_of("{\"name\": \"bad\xff\"}"), "name");
  EXPECT_EQ(field_of("{\"a\": 1, oops"), "");  // between members: at the object itself
  EXPECT_THROW(parse_strict_json("{\"re\": [50,]}"), JsonDocumentError);
}

TEST(StrictJson, AcceptedDocumentsReadAsNlohmannReadsThem) {
  const std::string text =
      R"({"settler_sweep": 1, "name": "π", "re": [1e-300, -0.0, 5e-324, 1.5], "n": null,
          "nested": [[1, [2, {"k": true}]], {}], "big": 18446744073709551615})";
  EXPECT_EQ(parse_strict_json(text), nlohmann::json::parse(text));
}

// Issue 38: a value nested 100 000 deep crashed the daemon (and `settler submit`) in a recursive
// copy after it was read; it is refused while parsing, naming the top-level field it is in.
TEST(StrictJson, NestingPastTheLimitIsRefusedNamingTheOutermostField) {
  const auto nested = [](std::size_t depth) {
    std::string s;
    for (std::size_t i = 0; i < depth; ++i) s += "{\"a\":";
    s += "1";
    s += std::string(depth, '}');
    return s;
  };
  EXPECT_EQ(field_of("{\"re\": " + nested(100000) + "}"), "re");
  EXPECT_EQ(field_of("[" + std::string(100000, '[') + std::string(100001, ']')), "[0]");
  try {
    parse_strict_json("{\"name\": \"x\", \"re\": " + nested(settler::io::kMaxJsonDepth) + "}");
    FAIL() << "accepted";
  } catch (const JsonDocumentError& e) {
    EXPECT_NE(std::string(e.what()).find("nested deeper than 64"), std::string::npos) << e.what();
  }
  // Up to the limit, counting the document itself, is read.
  EXPECT_EQ(field_of("{\"re\": " + nested(settler::io::kMaxJsonDepth - 1) + "}"), "(accepted)");
}
