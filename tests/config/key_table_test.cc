// A key table declared once: setting by key (any spelling), the ranges checked from the table,
// who reads a key and when, the listing, and the refusals, each naming the key.

#include "config/key_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>

namespace forcesync::config {
namespace {

using ::testing::HasSubstr;

enum class Mode { kSlow, kFast };

struct Settings {
  std::string controller = "adaptive";
  double duration = 0.0;
  double gain = 1.0;
  int ticks = 3;
  bool watch = false;
  Mode mode = Mode::kSlow;
  std::string path;
  std::chrono::milliseconds heartbeat{10};
};

KeyTable<Settings> Table() {
  using S = Settings;
  KeyTable<S> t;
  t.Add(TextKey<S>("run.controller", "the law", [](S& s) -> std::string& { return s.controller; }));
  Interval duration = Closed(1e-6, 1e6, "s");
  duration.allow_zero = true;
  t.Add(NumberKey<S>("run.duration", "length [s]", [](S& s) -> double& {
          return s.duration;
        }).Allowed(duration));
  t.Add(NumberKey<S>("law.gain", "gain", [](S& s) -> double& { return s.gain; })
            .Allowed(Positive())
            .UsedBy("learning", [](const S& s) { return s.controller == "learning"; }));
  t.Add(WholeKey<S>(
            "sensor.delay", "delay [ticks]", [](S& s) -> int& { return s.ticks; }, 0, 100)
            .When("mode = fast", [](const S& s) { return s.mode == Mode::kFast; }));
  t.Add(FlagKey<S>("monitor.lyapunov", "watch", [](S& s) -> bool& { return s.watch; }));
  t.Add(ChoiceKey<S>("drive.mode", "mode", [](S& s) -> Mode& { return s.mode; },
                     {{"slow", Mode::kSlow}, {"fast", Mode::kFast}}));
  t.Add(TextKey<S>(
      "intention.csv", "a file", [](S& s) -> std::string& { return s.path; },
      [](std::string_view k, std::string_view v) {
        if (v.find('\n') != std::string_view::npos)
          throw std::invalid_argument(std::string(k) + ": a path has no line break");
      }));
  t.Add(MillisecondsKey<S>(
            "epos2.heartbeat", "period [s]",
            [](S& s) -> std::chrono::milliseconds& { return s.heartbeat; }, 1, 65535)
            .Required());
  KeyEntry<S> old{"law.old_gain", "the gain of release 0.2",
                  [](const S& s) { return FormatNumber(s.gain); },
                  [](S& s, std::string_view k, std::string_view v) { s.gain = ParseNumber(k, v); }};
  t.Add(std::move(old).Deprecated("law.gain"));
  return t;
}

TEST(KeyTableTest, SetsEveryKindByItsKey) {
  const KeyTable<Settings> t = Table();
  Settings s;
  EXPECT_EQ(t.Set(s, "run.duration", "3").key, "run.duration");
  EXPECT_EQ(s.duration, 3.0);
  t.Set(s, "sensor.delay", "1e1");
  EXPECT_EQ(s.ticks, 10);
  t.Set(s, "monitor.lyapunov", "on");
  EXPECT_TRUE(s.watch);
  t.Set(s, "drive.mode", "fast");
  EXPECT_EQ(s.mode, Mode::kFast);
  t.Set(s, "epos2.heartbeat", "0.02");
  EXPECT_EQ(s.heartbeat.count(), 20);
  EXPECT_EQ(t.Find("drive.mode")->get(s), "fast");
  EXPECT_EQ(t.Find("monitor.lyapunov")->get(s), "true");
  EXPECT_EQ(t.Find("epos2.heartbeat")->get(s), "0.02");
}

TEST(KeyTableTest, ARenamedSpellingFindsItsKeyAndWarns) {
  const KeyTable<Settings> t = Table();
  Settings s;
  const KeyAssignment a = t.Set(s, "duration", "4");  // release 0.1's spelling
  EXPECT_EQ(a.key, "run.duration");
  EXPECT_EQ(s.duration, 4.0);
  EXPECT_THAT(a.warning, HasSubstr("key 'duration' is deprecated: use 'run.duration'"));
  const KeyAssignment b = t.Set(s, "law.old_gain", "2");
  EXPECT_EQ(s.gain, 2.0);
  EXPECT_THAT(b.warning, HasSubstr("key 'law.old_gain' is deprecated: use 'law.gain'"));
  for (const KeyInfo& k : t.Infos(s)) EXPECT_NE(k.key, "law.old_gain");  // not listed
}

TEST(KeyTableTest, RefusalsNameTheKeyAndLeaveTheConfigAlone) {
  const KeyTable<Settings> t = Table();
  Settings s;
  try {
    t.Set(s, "run.durration", "3");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown key 'run.durration'; known keys: run.controller, "
                                    "run.duration, law.gain"));
    EXPECT_THAT(e.what(), ::testing::Not(HasSubstr("law.old_gain")));
  }
  EXPECT_THROW(t.Set(s, "sensor.delay", "101"), std::invalid_argument);
  EXPECT_EQ(s.ticks, 3);
  EXPECT_THROW(t.Set(s, "drive.mode", "medium"), std::invalid_argument);
  EXPECT_EQ(s.mode, Mode::kSlow);
  EXPECT_THROW(t.Set(s, "intention.csv", "a\nb"), std::invalid_argument);
  EXPECT_EQ(s.path, "");
  // A number is parsed when set and ranged when checked.
  t.Set(s, "law.gain", "-1");
  try {
    t.CheckRanges(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "law.gain = -1 is out of range; allowed: > 0");
  }
  t.Set(s, "law.gain", "1");
  t.Set(s, "run.duration", "0");  // the sentinel
  EXPECT_NO_THROW(t.CheckRanges(s));
  t.Set(s, "run.duration", "nan");
  EXPECT_THROW(t.CheckRanges(s), std::invalid_argument);
}

TEST(KeyTableTest, WhoReadsAKeyAndWhenIsDeclaredWithIt) {
  const KeyTable<Settings> t = Table();
  Settings s;
  EXPECT_FALSE(t.InEffect(s, "law.gain"));
  s.controller = "learning";
  EXPECT_TRUE(t.InEffect(s, "law.gain"));
  EXPECT_FALSE(t.InEffect(s, "sensor.delay"));
  s.mode = Mode::kFast;
  EXPECT_TRUE(t.InEffect(s, "sensor.delay"));
  EXPECT_FALSE(t.InEffect(s, "no.such.key"));
  const std::vector<KeyInfo> infos = t.Infos(s);
  ASSERT_EQ(infos.size(), 8u);
  EXPECT_EQ(infos[2].key, "law.gain");
  EXPECT_EQ(infos[2].allowed, "> 0");
  EXPECT_EQ(infos[2].used_by, "learning");
  EXPECT_EQ(infos[3].used_by, "all; mode = fast");
  EXPECT_EQ(infos[3].allowed, "a whole number from 0 to 100");
  EXPECT_EQ(infos[5].allowed, "slow | fast");
  EXPECT_TRUE(infos[7].required);
}

TEST(KeyTableTest, AKeyDeclaredTwiceIsADeclarationSlip) {
  KeyTable<Settings> t = Table();
  EXPECT_THROW(t.Add(NumberKey<Settings>("law.gain", "again",
                                         [](Settings& s) -> double& { return s.gain; })),
               std::logic_error);
}

// A config embedded twice (an arm's two joints with the wrist's keys): every entry of the inner
// table rebased under a prefix reaches its own part.
struct TwoSettings {
  Settings left, right;
};

KeyTable<TwoSettings> RebasedTable() {
  KeyTable<TwoSettings> t;
  const KeyTable<Settings> inner = Table();
  for (const KeyEntry<Settings>& e : inner.entries()) {
    if (!e.replaced_by.empty()) continue;
    t.Add(Rebased<TwoSettings>(
        e, "left." + e.key, [](auto& c) -> auto& { return c.left; }));
    t.Add(Rebased<TwoSettings>(
        e, "right." + e.key, [](auto& c) -> auto& { return c.right; }));
  }
  return t;
}

TEST(KeyTableTest, ARebasedKeySetsAndReadsItsOwnPart) {
  const KeyTable<TwoSettings> t = RebasedTable();
  TwoSettings s;
  EXPECT_EQ(t.Set(s, "left.law.gain", "2").key, "left.law.gain");
  EXPECT_EQ(s.left.gain, 2.0);
  EXPECT_EQ(s.right.gain, 1.0);
  t.Set(s, "right.drive.mode", "fast");
  EXPECT_EQ(s.right.mode, Mode::kFast);
  EXPECT_EQ(s.left.mode, Mode::kSlow);
  EXPECT_EQ(t.Find("right.drive.mode")->get(s), "fast");
  EXPECT_EQ(t.Find("left.drive.mode")->get(s), "slow");
  t.Set(s, "right.epos2.heartbeat", "0.05");
  EXPECT_EQ(s.right.heartbeat.count(), 50);
  EXPECT_EQ(t.Find("right.epos2.heartbeat")->get(s), "0.05");
  EXPECT_FALSE(t.Has("law.gain"));  // only the rebased names
}

TEST(KeyTableTest, ARebasedKeyKeepsItsRangeHelpAndWhoReadsItAndIsNamedByItsNewKey) {
  const KeyTable<TwoSettings> t = RebasedTable();
  TwoSettings s;
  // The setter's refusal names the key as it was given.
  try {
    t.Set(s, "left.sensor.delay", "101");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("left.sensor.delay"));
  }
  EXPECT_EQ(s.left.ticks, 3);
  // The range is checked against the part's value, under the new name.
  t.Set(s, "right.law.gain", "-1");
  try {
    t.CheckRanges(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "right.law.gain = -1 is out of range; allowed: > 0");
  }
  // Who reads it and when: the part's own controller and mode decide.
  EXPECT_FALSE(t.InEffect(s, "left.law.gain"));
  s.left.controller = "learning";
  EXPECT_TRUE(t.InEffect(s, "left.law.gain"));
  EXPECT_FALSE(t.InEffect(s, "right.law.gain"));
  s.right.mode = Mode::kFast;
  EXPECT_TRUE(t.InEffect(s, "right.sensor.delay"));
  EXPECT_FALSE(t.InEffect(s, "left.sensor.delay"));
  const std::vector<KeyInfo> infos = t.Infos(s);
  ASSERT_EQ(infos.size(), 16u);
  const auto info = [&](const std::string& key) {
    for (const KeyInfo& i : infos)
      if (i.key == key) return i;
    ADD_FAILURE() << key;
    return KeyInfo{};
  };
  EXPECT_EQ(info("left.law.gain").help, "gain");
  EXPECT_EQ(info("left.law.gain").allowed, "> 0");
  EXPECT_EQ(info("left.law.gain").used_by, "learning");
  EXPECT_EQ(info("right.sensor.delay").used_by, "all; mode = fast");
  EXPECT_EQ(info("right.law.gain").number, -1.0);
  EXPECT_TRUE(info("left.epos2.heartbeat").required);
  EXPECT_FALSE(info("left.law.gain").required);
}

// Required values the user must give start unset (a NaN number, an empty text).
struct Rig {
  double velocity = std::nan("");
  double gain = 1.0;
  double lever = std::nan("");
  std::string uri;
};

KeyTable<Rig> RigTable() {
  KeyTable<Rig> t;
  t.Add(NumberKey<Rig>("limits.velocity", "|velocity| limit [rad/s]",
                       [](Rig& r) -> double& { return r.velocity; })
            .Allowed(Positive("rad/s"))
            .Required());
  t.Add(NumberKey<Rig>("law.gain", "gain", [](Rig& r) -> double& {
          return r.gain;
        }).Allowed(Positive()));
  t.Add(NumberKey<Rig>("limits.lever", "optional lever [m]", [](Rig& r) -> double& {
          return r.lever;
        }).Allowed(Positive("m")));
  t.Add(TextKey<Rig>("can.uri", "the CAN bus", [](Rig& r) -> std::string& {
          return r.uri;
        }).Required());
  return t;
}

TEST(KeyTableTest, KeyTableProblemsNameEachRequiredKeyUnsetAndEachValueOutOfRange) {
  const KeyTable<Rig> t = RigTable();
  const auto all = [](const std::string&) { return true; };
  Rig r;
  EXPECT_EQ(KeyTableProblems(t, r, all),
            (std::vector<std::string>{"limits.velocity is missing: |velocity| limit [rad/s]",
                                      "can.uri is missing: the CAN bus"}));
  t.Set(r, "limits.velocity", "-2");
  t.Set(r, "law.gain", "0");
  t.Set(r, "can.uri", "slcan:/dev/ttyACM0");
  const std::vector<std::string> p = KeyTableProblems(t, r, all);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_THAT(p[0], HasSubstr("limits.velocity = -2 is out of range; allowed: "));
  EXPECT_EQ(p[1], "law.gain = 0 is out of range; allowed: > 0");
  // An optional value left unset is no problem; given, it is ranged.
  t.Set(r, "limits.velocity", "2");
  t.Set(r, "law.gain", "1");
  EXPECT_TRUE(KeyTableProblems(t, r, all).empty());
  t.Set(r, "limits.lever", "-0.1");
  EXPECT_THAT(KeyTableProblems(t, r, all),
              ::testing::ElementsAre(HasSubstr("limits.lever = -0.1 is out of range")));
}

TEST(KeyTableTest, KeyTableProblemsLookOnlyAtTheKeysSelected) {
  const KeyTable<Rig> t = RigTable();
  Rig r;
  r.gain = -1;
  EXPECT_EQ(KeyTableProblems(t, r, [](const std::string& k) { return k.rfind("can.", 0) == 0; }),
            std::vector<std::string>{"can.uri is missing: the CAN bus"});
  EXPECT_TRUE(KeyTableProblems(t, r, [](const std::string&) { return false; }).empty());
}

}  // namespace
}  // namespace forcesync::config
