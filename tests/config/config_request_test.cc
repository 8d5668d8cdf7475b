// A command's --config file, flags and --set assignments, applied once for every command in the
// same precedence, with where each key was set and the refusals named by where they came from.

#include "config/config_request.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "config/usage_error.h"

namespace forcesync::config {
namespace {

using ::testing::HasSubstr;

/// A setter over a plain map, with "controller" renamed and "bad.*" refused.
struct Store {
  std::map<std::string, std::string> values;
  KeyAssignment Set(std::string_view key, std::string_view value) {
    const std::string canonical(CanonicalKey(key));
    if (canonical.rfind("bad.", 0) == 0)
      throw std::invalid_argument(canonical + ": '" + std::string(value) + "' is not a number");
    values[canonical] = std::string(value);
    return {canonical, canonical != key ? DeprecationMessage(key, canonical) : ""};
  }
};

KeyOrigins Apply(const ConfigRequest& request, Store* store) {
  return ApplyConfigRequest(
      request, [store](std::string_view k, std::string_view v) { return store->Set(k, v); });
}

TEST(ConfigRequestTest, LaterSourcesWinAndEachKeyRemembersWhereItWasSet) {
  ConfigRequest request;
  request.config_text = "human: {k_h: 10}\nrun.duration: 2\n";
  request.config_file = "run.yaml";
  request.flags = {{"--duration", "run.duration", "3"}};
  request.sets = {"human.k_h=60", "controller=nn"};
  Store store;
  const KeyOrigins origins = Apply(request, &store);
  EXPECT_EQ(store.values["human.k_h"], "60");
  EXPECT_EQ(store.values["run.duration"], "3");
  EXPECT_EQ(store.values["run.controller"], "nn");
  EXPECT_EQ(origins.where.at("human.k_h"), "--set human.k_h=60");
  EXPECT_EQ(origins.where.at("run.duration"), "--duration 3");
  ASSERT_EQ(origins.warnings.size(), 1u);
  EXPECT_THAT(origins.warnings[0],
              HasSubstr("--set controller=nn: key 'controller' is deprecated: use "
                        "'run.controller'"));
}

TEST(ConfigRequestTest, RefusalsSayWhereTheyCameFrom) {
  Store store;
  auto refusal = [&](ConfigRequest request) {
    try {
      Apply(request, &store);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  ConfigRequest bad_set;
  bad_set.sets = {"human.k_h"};
  EXPECT_EQ(refusal(bad_set), "--set 'human.k_h': expected KEY=VALUE (e.g. --set human.k_h=60)");
  ConfigRequest bad_value;
  bad_value.sets = {"bad.k=x"};
  EXPECT_EQ(refusal(bad_value), "--set bad.k=x: bad.k: 'x' is not a number");
  ConfigRequest in_file;
  in_file.config_text = "a: 1\nbad:\n  k: y\n";
  in_file.config_file = "c.yaml";
  EXPECT_EQ(refusal(in_file), "c.yaml:3: bad.k: 'y' is not a number");
  ConfigRequest twice;
  twice.config_text = "duration: 1\nrun.duration: 2\n";
  EXPECT_THAT(refusal(twice), HasSubstr("<config>:2: key 'run.duration' is given twice (first at "
                                        "line 1 as 'duration'; both name 'run.duration')"));
  ConfigRequest forbidden;
  forbidden.sets = {"scenario=periodic"};
  forbidden.forbidden_keys = {"run.scenario"};
  forbidden.forbidden_reason = "paper runs every scenario";
  EXPECT_EQ(refusal(forbidden),
            "--set scenario=periodic: key 'scenario' cannot be set here: paper runs every "
            "scenario");
}

TEST(ConfigRequestTest, ARefusalIsToldWhereItsKeysWereSet) {
  const std::map<std::string, std::string> where = {{"human.k_h", "--set human.k_h=-1"},
                                                    {"intention.omega", "run.yaml:3"}};
  EXPECT_EQ(WithOrigins("human.k_h = -1 is out of range; allowed: > 0 N/m", where),
            "human.k_h = -1 is out of range; allowed: > 0 N/m (set by --set human.k_h=-1)");
  EXPECT_EQ(WithOrigins("learning.period = 4.0001 is out of range; allowed: a whole number of "
                        "ticks, T = 2 pi/intention.omega",
                        where),
            "learning.period = 4.0001 is out of range; allowed: a whole number of ticks, T = 2 "
            "pi/intention.omega (intention.omega set by run.yaml:3)");
  EXPECT_EQ(WithOrigins("nothing set here", where), "nothing set here");
}

}  // namespace
}  // namespace forcesync::config
