// The live flags of `forcesync simulate`, `hardware` and `emulate` (docs/live.md, "The
// commands"), run as a user runs them: every bad --live, --live-*, --set-at is refused with exit
// status 2 and one line naming what was wrong and what is allowed, before anything is written —
// and a non-loopback address without --live-allow-non-loopback before any socket exists (the
// process runs where socket(2) kills it). And: --set-at changes a parameter at its time, recorded
// in parameter_changes.csv and summary.json's parameter_changes. Loopback only; nothing here
// binds or sends to another address.

#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/support/emulate_process.h"
#include "tests/support/no_sockets.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using namespace forcesync;

class LiveFlags : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = scratch_.path(); }

  // `args` refused with status 2, one error line containing `needle`, DIR never created, and no
  // socket made on the way.
  void ExpectRefused(std::vector<std::string> args, const std::string& needle) {
    const fs::path out = dir_ / ("out" + std::to_string(++runs_));
    if (args.front() != "emulate") {
      args.push_back("--out");
      args.push_back(out.string());
    }
    const test::ProcessOutcome o = test::RunToEndWithoutSockets(FORCESYNC_BINARY, args, dir_);
    EXPECT_NE(o.status, 1000 + SIGSYS) << "a socket was made before the refusal: " << o.err;
    EXPECT_EQ(o.status, 2) << o.err;
    EXPECT_NE(o.err.find(needle), std::string::npos) << "expected '" << needle << "' in: " << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_FALSE(fs::exists(out)) << "the output directory was created";
  }

  std::vector<std::string> Simulate(std::vector<std::string> extra) {
    std::vector<std::string> args{"simulate", "--rig",      "wrist",  "--duration",
                                  "1",        "--no-plots", "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
  std::vector<std::string> Hardware(std::vector<std::string> extra) {
    std::vector<std::string> args{
        "hardware", "--config",
        std::string(FORCESYNC_SOURCE_DIR) + "/examples/rigs/emulated_wrist.yaml", "--no-plots"};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }

  forcesync::test::TestDirectory scratch_{"forcesync_live_flags"};
  fs::path dir_;
  int runs_ = 0;
};

TEST_F(LiveFlags, ANonLoopbackAddressIsRefusedBeforeAnySocketWithoutItsFlag) {
  ExpectRefused(Simulate({"--live", "0.0.0.0:8765"}), "--live-allow-non-loopback");
  ExpectRefused(Simulate({"--live", "[::]:0"}), "--live-allow-non-loopback");
  ExpectRefused(Hardware({"--live", "192.0.2.1:0"}), "--live-allow-non-loopback");
  ExpectRefused({"emulate", "--can", "slcan:pty", "--netft", "127.0.0.1:0", "--live", "0.0.0.0:0"},
                "--live-allow-non-loopback");
}

TEST_F(LiveFlags, MalformedAddressesAndLiveOptionsAreRefused) {
  ExpectRefused(Simulate({"--live", "host:port"}), "--live 'host:port'");
  ExpectRefused(Simulate({"--live", "70000"}), "--live '70000': expected [HOST:]PORT");
  ExpectRefused(Simulate({"--live-wait", "1"}), "--live-wait needs --live");
  ExpectRefused(Simulate({"--live", "127.0.0.1:0", "--live-wait", "99"}), "--live-wait 99");
  ExpectRefused(Simulate({"--live", "127.0.0.1:0", "--live-speed", "-1"}), "--live-speed -1");
  ExpectRefused(Simulate({"--live-allow-non-loopback"}), "needs --live");
  ExpectRefused(Hardware({"--live-tune"}), "--live-tune needs --live");
}

TEST_F(LiveFlags, SetAtIsRefusedForAnUnknownNameAValueOutOfRangeOrABadTime) {
  ExpectRefused(Simulate({"--set-at", "0.5:controller/nothing.K=1"}),
                "no parameter 'controller/nothing.K'; its parameters are: ");
  ExpectRefused(Simulate({"--set-at", "0.5:controller/impedance_filter.c_d=-1"}), "out of range");
  ExpectRefused(Simulate({"--set-at", "2:controller/impedance_filter.c_d=1"}),
                "time 2 s is outside the run; allowed [0, 1] s");
  ExpectRefused(Simulate({"--set-at", "-0.5:controller/impedance_filter.c_d=1"}),
                "outside the run");
  ExpectRefused(Simulate({"--set-at", "soon:controller/impedance_filter.c_d=1"}),
                "expected T:NAME=VALUE");
  ExpectRefused(Simulate({"--set-at", "0.5:controller/impedance_filter.c_d"}),
                "expected T:NAME=VALUE");
}

// On every rig: the impedance filter's c_d is a parameter of both controllers.
TEST_F(LiveFlags, SetAtChangesAParameterAtItsTimeAndRecordsItOnEveryRig) {
  for (const std::string rig : {"arm", "wrist"}) {
    SCOPED_TRACE(rig);
    const fs::path out = dir_ / ("set_at_" + rig);
    const test::ProcessOutcome o = test::RunToEnd(
        FORCESYNC_BINARY,
        {"simulate", "--rig", rig, "--duration", "1", "--no-plots", "--quiet", "--set-at",
         "0.5:controller/impedance_filter.c_d=1.2", "--out", out.string()},
        dir_);
    ASSERT_EQ(o.status, 0) << o.err;
    const nlohmann::json summary = test::ReadJsonFile(out / "summary.json");
    ASSERT_EQ(summary["parameter_changes"].size(), 1u) << summary["parameter_changes"];
    const nlohmann::json& change = summary["parameter_changes"][0];
    EXPECT_EQ(change["t"], 0.5);
    EXPECT_EQ(change["name"], "controller/impedance_filter.c_d");
    EXPECT_EQ(change["new"], 1.2);
    EXPECT_NE(change["old"], 1.2);
    EXPECT_FALSE(summary.contains("live")) << "no live counters without --live";
    const std::string csv = test::ReadWholeFile(out / "parameter_changes.csv");
    const std::string head = "t,name,old,new\n0.5,controller/impedance_filter.c_d,";
    ASSERT_EQ(csv.rfind(head, 0), 0u) << csv;
    ASSERT_EQ(csv.substr(csv.size() - 5), ",1.2\n") << csv;
    EXPECT_EQ(std::stod(csv.substr(head.size())), change["old"].get<double>()) << csv;
    const auto files = summary["files"].get<std::vector<std::string>>();
    EXPECT_NE(std::find(files.begin(), files.end(), "parameter_changes.csv"), files.end());
  }
}

}  // namespace
