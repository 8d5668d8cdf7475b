#include "live/live_channel.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace forcesync::live {
namespace {

using Kind = LiveField::Kind;

TEST(LiveChannel, SchemaListsTimeAndFieldsWithUnits) {
  LiveChannel c("/trajectory/force", "forcesync.Force",
                {{"f", Kind::kNumber, "N"}, {"state", Kind::kText, ""}});
  const auto schema = nlohmann::json::parse(c.JsonSchema());
  EXPECT_EQ(schema["type"], "object");
  EXPECT_EQ(schema["properties"]["t"]["type"], "number");
  EXPECT_EQ(schema["properties"]["f"]["description"], "[N]");
  EXPECT_EQ(schema["properties"]["state"]["type"], "string");
  EXPECT_EQ(schema["required"].size(), 3u);
  EXPECT_EQ(c.num_numbers(), 1);
  EXPECT_EQ(c.num_texts(), 1);
}

TEST(LiveChannel, PayloadRoundTripsDoublesAndEscapesTexts) {
  LiveChannel c("/a", "s",
                {{"x", Kind::kNumber, ""}, {"y", Kind::kNumber, ""}, {"s", Kind::kText, ""}});
  const double numbers[2] = {0.1 + 0.2, std::nan("")};
  const std::string_view texts[1] = {"fault \"x\"\n"};
  std::string out;
  c.FormatPayload(1.0 / 3.0, numbers, texts, &out);
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["t"].get<double>(), 1.0 / 3.0);
  EXPECT_EQ(j["x"].get<double>(), 0.1 + 0.2);  // shortest round-trip form: bit-exact
  EXPECT_TRUE(j["y"].is_null());               // NaN is not JSON: null
  EXPECT_EQ(j["s"], "fault \"x\"\n");
}

TEST(LiveChannel, RefusesBadDeclarations) {
  EXPECT_THROW(LiveChannel("no-slash", "s", {}), std::invalid_argument);
  EXPECT_THROW(LiveChannel("/a", "s", {{"t", Kind::kNumber, ""}}), std::invalid_argument);
  EXPECT_THROW(LiveChannel("/a", "s", {{"x", Kind::kNumber, ""}, {"x", Kind::kNumber, ""}}),
               std::invalid_argument);
  std::vector<LiveField> many;
  for (int i = 0; i < 33; ++i)
    many.push_back({std::string("x").append(std::to_string(i)), Kind::kNumber, ""});
  try {
    LiveChannel("/a", "s", many);
    FAIL() << "33 numeric fields accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at most 32"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace forcesync::live
