// The arm on the robot (issue 17), as a user meets it — each fault of either node, the dry run,
// the monitors and the position mode: `forcesync hardware --rig
// arm` against a real `forcesync emulate --rig arm` (two EPOS2 nodes on one cannelloni bus on
// 127.0.0.1, the Net F/T at the hand on 127.0.0.1), the fault injected by the emulator's own flag
// on one node (`--fault KIND@enable+T:node=N`) or brought about by the rig's limits. Every run must
// end with the cause named in summary.json (and the node where the cause is a node's), both
// joints stopped — the rig's record says each drive reached a stopped state after the quick stop,
// and the emulator's log says neither node is left in "operation enabled" — and the data so far
// kept. A fault before the enable (an SDO abort in the start-up) enables neither node.
//
// Each test keeps 1 kHz deadlines against the wall clock: ctest runs them alone (RUN_SERIAL;
// tests/apps/CMakeLists.txt).

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/emulate_process.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using forcesync::test::EmulateProcess;
using forcesync::test::ForcesyncProcess;
using forcesync::test::FreeUdpPort;
using forcesync::test::ReadJsonFile;
using forcesync::test::ReadWholeFile;
using nlohmann::json;

class ArmHardware : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = scratch_.path(); }

  struct Outcome {
    int status = -1;
    std::string err;
    json hw;                     ///< summary.json's "hardware"
    std::vector<json> emulator;  ///< the emulator's log
  };

  // The arm's emulator for `scenario` with `faults` (each a --fault SPEC), ready.
  std::unique_ptr<EmulateProcess> StartEmulator(const std::string& scenario,
                                                const std::vector<std::string>& faults,
                                                std::vector<std::string>* endpoints) {
    const int master_port = FreeUdpPort();
    std::vector<std::string> args{
        "--rig",      "arm",
        "--can",      "cannelloni:127.0.0.1:" + std::to_string(master_port) + "?local=0",
        "--netft",    "127.0.0.1:0",
        "--log",      (dir_ / "emulate.jsonl").string(),
        "--set",      "run.scenario=" + scenario,
        "--duration", "120"};
    for (const std::string& f : faults) {
      args.push_back("--fault");
      args.push_back(f);
    }
    auto e = std::make_unique<EmulateProcess>(FORCESYNC_BINARY, dir_, args);
    EXPECT_TRUE(e->WaitReady()) << e->Stderr();
    *endpoints = {"--set",
                  "can.uri=cannelloni:" + e->cannelloni() +
                      "?local=" + std::to_string(master_port) + "&batch=on",
                  "--set", "netft.port=" + std::to_string(e->netft_port())};
    return e;
  }

  std::vector<std::string> HardwareArgs(const std::string& scenario, const std::string& controller,
                                        double duration_s, const std::vector<std::string>& sets,
                                        const std::vector<std::string>& endpoints) const {
    std::vector<std::string> args{
        "hardware",
        "--rig",
        "arm",
        "--config",
        std::string(FORCESYNC_SOURCE_DIR) + "/examples/rigs/emulated_arm.yaml",
        "--scenario",
        scenario,
        "--controller",
        controller,
        "--duration",
        std::to_string(duration_s),
        "--no-plots",
        "--out",
        (dir_ / "hw").string()};
    for (const std::string& s : sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    args.insert(args.end(), endpoints.begin(), endpoints.end());
    args.insert(args.end(), flags_.begin(), flags_.end());
    return args;
  }

  // One hardware run of `scenario` against the emulator with `faults`, the rig's keys `sets`.
  Outcome Run(const std::string& scenario, const std::string& controller,
              const std::vector<std::string>& faults, const std::vector<std::string>& sets = {},
              double duration_s = 8.0) {
    std::vector<std::string> endpoints;
    std::unique_ptr<EmulateProcess> e = StartEmulator(scenario, faults, &endpoints);
    Outcome o;
    const forcesync::test::ProcessOutcome h = forcesync::test::RunToEnd(
        FORCESYNC_BINARY, HardwareArgs(scenario, controller, duration_s, sets, endpoints), dir_);
    EXPECT_EQ(e->Stop(SIGTERM), 0) << e->Stderr();
    o.status = h.status;
    o.err = h.err;
    o.emulator = e->Log();
    if (fs::exists(dir_ / "hw/summary.json"))
      o.hw = ReadJsonFile(dir_ / "hw/summary.json")["hardware"];
    else
      ADD_FAILURE() << "no summary.json: " << h.err;
    return o;
  }

  // Each node's 402 states in the emulator's log, in order.
  static std::vector<std::string> States(const Outcome& o, int node) {
    std::vector<std::string> states;
    for (const json& l : o.emulator)
      if (l.value("src", "") == "epos2" && l.value("kind", "") == "402-state" &&
          l.value("node", 0) == node)
        states.push_back(l.value("detail", ""));
    return states;
  }
  static bool Began(const std::string& text, const std::string& prefix) {
    return text.rfind(prefix, 0) == 0;
  }

  // The run ended in a fault with `cause` (and the node, where it is a node's), and both joints
  // were stopped: the rig watched each drive reach a stopped state after the quick stop it sent
  // in the tick of detection, and the emulator left neither node enabled.
  void ExpectFaultWithBothJointsStopped(const Outcome& o, const std::string& cause, int node) {
    EXPECT_NE(o.status, 0) << o.err;
    EXPECT_EQ(o.hw.value("outcome", ""), "fault") << o.hw.dump(1).substr(0, 3000);
    ASSERT_TRUE(o.hw["fault"].is_object()) << o.hw.dump(1).substr(0, 3000);
    EXPECT_EQ(o.hw["fault"].value("cause", ""), cause) << o.hw["fault"].dump();
    if (node == 0)
      EXPECT_TRUE(o.hw["fault"]["node"].is_null()) << o.hw["fault"].dump();
    else
      EXPECT_EQ(o.hw["fault"]["node"], node) << o.hw["fault"].dump();
    EXPECT_EQ(o.hw["quick_stop"].value("sent", false), true) << o.hw["quick_stop"].dump();
    for (int j : {1, 2}) {
      const std::string who = "joint " + std::to_string(j) + " (node " + std::to_string(j) + ")";
      bool watched = false;
      for (const json& e : o.hw["events"])
        if (e.value("what", "").rfind(who + " reached", 0) == 0) watched = true;
      EXPECT_TRUE(watched) << who << " not watched to a stop: " << o.hw["events"].dump(1);
      const std::vector<std::string> states = States(o, j);
      ASSERT_FALSE(states.empty()) << "node " << j;
      EXPECT_TRUE(std::any_of(states.begin(), states.end(),
                              [](const std::string& s) { return Began(s, "operation enabled"); }))
          << "node " << j << " was never enabled";
      EXPECT_FALSE(Began(states.back(), "operation enabled"))
          << "node " << j << " left enabled: " << states.back();
    }
    EXPECT_NE(o.hw["final_drive_state"].get<std::string>().find("joint 2 (node 2)"),
              std::string::npos)
        << o.hw["final_drive_state"];
    const std::string csv = ReadWholeFile(dir_ / "hw/trajectory.csv");
    EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 100) << "the data so far is not kept";
    std::cout << "[ figures  ] " << cause << ": " << o.hw["fault"].value("message", "")
              << "; stopped: " << o.hw["final_drive_state"] << "\n";
  }

  forcesync::test::TestDirectory scratch_{"forcesync_arm_hardware"};
  fs::path dir_;
  std::vector<std::string> flags_;  ///< more flags of the hardware run
};

/// Each fault (the cause named, both joints stopped).
class ArmHardwareFaults : public ArmHardware {};
/// What runs without a fault.
class ArmHardwareOnEmulator : public ArmHardware {};

/// The faults of one node, on either.
class ArmHardwareFaultsOnNode : public ArmHardwareFaults,
                                public ::testing::WithParamInterface<int> {};

// The node's heartbeat stops (its emulator sends none from 2 s after the enable): the master
// reports it lost after epos2.heartbeat_timeout (0.5 s in the rig file), the supervisor latches
// drive-heartbeat-lost for that node and quick-stops both.
TEST_P(ArmHardwareFaultsOnNode, ItsHeartbeatStopsAndBothJointsStop) {
  const int node = GetParam();
  const Outcome o =
      Run("point-to-point", "adaptive", {"heartbeat-stop@enable+2:node=" + std::to_string(node)});
  ExpectFaultWithBothJointsStopped(o, "drive-heartbeat-lost", node);
  EXPECT_NE(o.hw["fault"].value("message", "").find("node " + std::to_string(node)),
            std::string::npos);
}

// The node sends an EMCY and goes to its fault reaction: drive-emcy for that node, both stopped.
TEST_P(ArmHardwareFaultsOnNode, AnEmcyStopsBothJoints) {
  const int node = GetParam();
  const Outcome o =
      Run("point-to-point", "adaptive", {"emcy@enable+2:0x3210:node=" + std::to_string(node)});
  // The EMCY and the 402 fault reaction arrive together: the first the supervisor sees is
  // either, each naming the node.
  const std::string cause = o.hw["fault"].is_object() ? o.hw["fault"].value("cause", "") : "";
  EXPECT_TRUE(cause == "drive-emcy" || cause == "drive-state") << cause;
  ExpectFaultWithBothJointsStopped(o, cause, node);
}

// The node aborts an SDO of its start-up configuration (0x6410:01, the continuous current
// limit): the pre-flight fails naming the node and the object, neither node is enabled, and the
// configuration written so far is reset (NMT reset communication to both).
TEST_P(ArmHardwareFaultsOnNode, AnSdoAbortAtStartUpEnablesNeitherJoint) {
  const int node = GetParam();
  const Outcome o =
      Run("point-to-point", "adaptive", {"sdo-abort@0:0x6410.1:node=" + std::to_string(node)});
  EXPECT_NE(o.status, 0) << o.err;
  EXPECT_EQ(o.hw.value("outcome", ""), "preflight_failed") << o.hw.dump(1).substr(0, 2000);
  const std::string message = o.hw.value("message", "");
  EXPECT_NE(message.find("node " + std::to_string(node)), std::string::npos) << message;
  EXPECT_NE(message.find("0x6410"), std::string::npos) << message;
  for (int j : {1, 2})
    for (const std::string& s : States(o, j))
      EXPECT_FALSE(Began(s, "operation enabled") || Began(s, "switched on"))
          << "node " << j << " was switched on: " << s;
  int resets = 0;
  for (const json& l : o.emulator)
    if (l.value("src", "") == "epos2" && l.value("kind", "") == "nmt" &&
        l.value("detail", "").find("reset communication") != std::string::npos)
      ++resets;
  EXPECT_GE(resets, 2) << "the configuration begun was not reset on both nodes";
  std::cout << "[ figures  ] sdo abort on node " << node << ": " << message << "\n";
}

INSTANTIATE_TEST_SUITE_P(Nodes, ArmHardwareFaultsOnNode, ::testing::Values(1, 2),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return "Node" + std::to_string(i.param);
                         });

// Our heartbeat stops (the hardware process held by SIGSTOP for 1.5 s in its control phase: no
// heartbeat, no SYNC, no command): each drive consumes it with epos2.master_heartbeat_timeout =
// 0.5 s and faults by itself (EMCY 0x8130 on both nodes); resumed, the run ends in a fault.
TEST_F(ArmHardwareFaults, OurHeartbeatStopsAndBothDrivesFaultByThemselves) {
  std::vector<std::string> endpoints;
  std::unique_ptr<EmulateProcess> e = StartEmulator("point-to-point", {}, &endpoints);
  std::vector<std::string> args = HardwareArgs("point-to-point", "adaptive", 10.0, {}, endpoints);
  args.erase(args.begin());  // "hardware", the subcommand
  ForcesyncProcess hardware(FORCESYNC_BINARY, "hardware", args, dir_ / "hardware.stderr");
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(40);
  int enabled = 0;
  while (enabled < 2 && std::chrono::steady_clock::now() < until) {
    enabled = 0;
    for (const json& l : e->Log("epos2", "402-state"))
      if (l.value("detail", "").rfind("operation enabled", 0) == 0) ++enabled;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(enabled, 2) << hardware.Stderr();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  hardware.Signal(SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  hardware.Signal(SIGCONT);
  const int status = hardware.Wait(std::chrono::seconds(30));
  EXPECT_EQ(e->Stop(SIGTERM), 0) << e->Stderr();
  for (int node : {1, 2}) {
    int lost = 0, emcy = 0;
    for (const json& l : e->Log("epos2", "master-heartbeat-lost")) lost += l["node"] == node;
    for (const json& l : e->Log("epos2", "emcy"))
      emcy += l["node"] == node && l.value("code", "") == "0x8130";
    EXPECT_EQ(lost, 1) << "node " << node;
    EXPECT_GE(emcy, 1) << "node " << node;
  }
  EXPECT_NE(status, 0) << hardware.Stderr();
  ASSERT_TRUE(fs::exists(dir_ / "hw/summary.json")) << hardware.Stderr();
  const json hw = ReadJsonFile(dir_ / "hw/summary.json")["hardware"];
  EXPECT_EQ(hw["outcome"], "fault") << hw.dump(1).substr(0, 2000);
  const std::string cause = hw["fault"].is_object() ? hw["fault"].value("cause", "") : "";
  EXPECT_TRUE(cause == "drive-emcy" || cause == "drive-state" || cause == "deadline-misses" ||
              cause == "drive-feedback-stale" || cause == "drive-heartbeat-lost" ||
              cause == "sensor-stale")
      << cause;
  std::cout << "[ figures  ] after 1.5 s without our heartbeat both nodes faulted (0x8130); "
               "forcesync hardware ended with status "
            << status << ", cause " << cause << "\n";
}

// The Net F/T at the hand sends nothing for 1 s: its newest record passes limits.sensor_age
// (0.2 s in the rig file): sensor-stale, the arm's own cause (no node), both joints stopped.
TEST_F(ArmHardwareFaults, AStaleSensorStopsBothJoints) {
  const Outcome o = Run("point-to-point", "adaptive", {"sensor-stall@enable+2:1.0"});
  ExpectFaultWithBothJointsStopped(o, "sensor-stale", 0);
}

// The hand heads for x = 0.25 m (the point-to-point intention) through a workspace cut at
// x_max = 0.22 m: the supervisor stops the arm before the hand is out (it looks a tick plus the
// sample's age ahead), the arm's own cause, both joints stopped.
TEST_F(ArmHardwareFaults, TheHandLeavingTheWorkspaceStopsBothJoints) {
  const Outcome o = Run("point-to-point", "adaptive", {}, {"workspace.x_max=0.22"});
  ExpectFaultWithBothJointsStopped(o, "workspace", 0);
  EXPECT_GT(o.hw["fault"].value("value", 0.0), 0.22) << o.hw["fault"].dump();
  // The hand itself stayed inside: every logged x up to the fault (the control loop's ticks).
  double max_x = 0.0;
  std::istringstream csv(ReadWholeFile(dir_ / "hw/trajectory.csv"));
  std::string line;
  std::getline(csv, line);  // the header: t,x,…
  while (std::getline(csv, line))
    max_x = std::max(max_x, std::stod(line.substr(line.find(',') + 1)));
  EXPECT_LE(max_x, 0.22) << "the hand left the workspace";
}

// The periodic task's human pulls up to 5.2 N (simulate --rig arm): with limits.contact_force =
// 5 N the supervisor stops the arm when |F| at the hand passes it (≈ 2.7 s in), both joints.
TEST_F(ArmHardwareFaults, AContactForceAboveTheLimitStopsBothJoints) {
  const Outcome o = Run("periodic", "learning", {}, {"limits.contact_force=5"});
  ExpectFaultWithBothJointsStopped(o, "contact-force", 0);
  EXPECT_GT(o.hw["fault"].value("value", 0.0), 5.0);
  EXPECT_GT(o.hw["fault"].value("time", 0.0), 1.0) << "not the periodic task's pull";
}

// The dry run: every pre-flight item of both nodes, the predicted margin of the arm's loop (the
// closed-form arm, at the rig file's timing), exit 0, nothing enabled.
TEST_F(ArmHardwareOnEmulator, TheDryRunChecksBothNodesAndPredictsTheMargin) {
  std::vector<std::string> endpoints;
  std::unique_ptr<EmulateProcess> e = StartEmulator("point-to-point", {}, &endpoints);
  std::vector<std::string> args = HardwareArgs("point-to-point", "adaptive", 1.0, {}, endpoints);
  args.push_back("--dry-run");
  const forcesync::test::ProcessOutcome h = forcesync::test::RunToEnd(FORCESYNC_BINARY, args, dir_);
  EXPECT_EQ(e->Stop(SIGTERM), 0) << e->Stderr();
  ASSERT_EQ(h.status, 0) << h.err;
  EXPECT_NE(h.err.find("predicted stability margin at the rig file's timing: stable"),
            std::string::npos)
      << h.err;
  EXPECT_NE(h.err.find("arm.backend = analytic"), std::string::npos) << h.err;
  const json preflight = ReadJsonFile(dir_ / "hw/preflight.json");
  std::string items;
  for (const json& i : preflight["preflight"]["items"]) {
    EXPECT_TRUE(i.value("ok", false)) << i.dump();
    items += i.value("name", "") + "; ";
  }
  for (const char* item :
       {"limits set", "drive found and configured", "drive operational", "drive not in fault",
        "sensor streaming", "joint 1 (node 1) inside its limits",
        "joint 2 (node 2) inside its limits", "joint 1 (node 1): start angle reachable",
        "joint 2 (node 2): start angle reachable", "hand inside the workspace"})
    EXPECT_NE(items.find(item), std::string::npos) << item << " not in: " << items;
  EXPECT_TRUE(preflight["stability_margin"].value("stable", false))
      << preflight["stability_margin"].dump();
  for (const json& l : e->Log("epos2", "402-state"))
    EXPECT_NE(l.value("detail", "").rfind("operation enabled", 0), 0u) << "a dry run enabled";
}

// The monitors of `simulate` on every control tick of the arm: each item with its basis.
TEST_F(ArmHardwareOnEmulator, MonitorLyapunovWatchesTheArmsRun) {
  flags_ = {"--monitor", "lyapunov"};
  const Outcome o = Run("point-to-point", "adaptive", {}, {"limits.deadline_misses=100000"}, 4.0);
  ASSERT_EQ(o.status, 0) << o.err;
  const json summary = ReadJsonFile(dir_ / "hw/summary.json");
  ASSERT_TRUE(summary["stability"].contains("lyapunov")) << summary["stability"].dump(1);
  const json& l = summary["stability"]["lyapunov"];
  EXPECT_EQ(l["ticks"].get<long>(), 4001);
  EXPECT_EQ(l["measured_basis"], "measured");
  for (const auto& b : l["l2_budget"]) EXPECT_EQ(b["basis"], "model");
  EXPECT_TRUE(l["states"]["bounded"].get<bool>()) << l["states"].dump();
}

// Drives that close their own loops (joints.mode = position): the controller's q_d is each
// joint's position setpoint, and the hand follows the human as in current mode.
TEST_F(ArmHardwareOnEmulator, InPositionModeTheDrivesFollowTheControllersJointAngles) {
  const Outcome o = Run(
      "point-to-point", "adaptive", {},
      {"joints.mode=position", "joint1.limits.setpoint_rate=3", "joint2.limits.setpoint_rate=3"},
      6.0);
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.hw.value("outcome", ""), "completed") << o.hw.value("message", "");
  int position_modes = 0;
  for (const json& l : o.emulator)
    if (l.value("src", "") == "epos2" && l.value("kind", "") == "mode") {
      EXPECT_NE(l.value("detail", "").find("position mode"), std::string::npos) << l.dump();
      ++position_modes;
    }
  EXPECT_GE(position_modes, 2) << "each node set to position mode";
  // The hand moved towards the intention (0.25 m) from its start (0.2 m).
  std::istringstream csv(ReadWholeFile(dir_ / "hw/trajectory.csv"));
  std::string line, last;
  std::getline(csv, line);
  while (std::getline(csv, line)) last = line;
  const double x_end = std::stod(last.substr(last.find(',') + 1));
  EXPECT_GT(x_end, 0.24) << last;
}

}  // namespace
