#include "emulation/emulator_fault.h"

#include <gtest/gtest.h>

#include <string>

namespace forcesync::emulation {
namespace {

std::string Refusal(const std::string& text) {
  try {
    ParseEmulatorFault(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(EmulatorFaultTest, EveryKindWithItsArguments) {
  EmulatorFault f = ParseEmulatorFault("heartbeat-stop@2.5");
  EXPECT_EQ(f.kind, EmulatorFaultKind::kHeartbeatStop);
  EXPECT_EQ(f.base, FaultTimeBase::kReady);
  EXPECT_EQ(f.at_s, 2.5);
  EXPECT_FALSE(f.duration_s);
  EXPECT_EQ(f.text, "heartbeat-stop@2.5");

  f = ParseEmulatorFault("heartbeat-stop@enable+1:0.25");
  EXPECT_EQ(f.base, FaultTimeBase::kEnable);
  EXPECT_EQ(f.at_s, 1.0);
  EXPECT_EQ(f.duration_s, 0.25);

  f = ParseEmulatorFault("emcy@enable+0.5");
  EXPECT_EQ(f.kind, EmulatorFaultKind::kEmcy);
  EXPECT_EQ(f.error_code, 0x1000);  // EPOS2 "Generic Error"
  EXPECT_EQ(ParseEmulatorFault("emcy@1:0x2310").error_code, 0x2310);
  EXPECT_EQ(ParseEmulatorFault("emcy@1:8611").error_code, 0x8611);  // hexadecimal without 0x

  f = ParseEmulatorFault("sdo-silence@0:3");
  EXPECT_EQ(f.kind, EmulatorFaultKind::kSdoSilence);
  EXPECT_EQ(f.duration_s, 3.0);

  f = ParseEmulatorFault("sdo-abort@0:0x6065");
  EXPECT_EQ(f.kind, EmulatorFaultKind::kSdoAbort);
  EXPECT_EQ(f.object.index, 0x6065);
  EXPECT_TRUE(f.any_subindex);
  EXPECT_EQ(f.abort_code, 0x08000020u);
  f = ParseEmulatorFault("sdo-abort@0:1016.01:0x06090030");
  EXPECT_EQ(f.object.index, 0x1016);
  EXPECT_EQ(f.object.subindex, 0x01);
  EXPECT_FALSE(f.any_subindex);
  EXPECT_EQ(f.abort_code, 0x06090030u);

  f = ParseEmulatorFault("rdt-drop@enable+1:0.1");
  EXPECT_EQ(f.kind, EmulatorFaultKind::kRdtDrop);
  EXPECT_EQ(f.fraction, 0.1);
  f = ParseEmulatorFault("rdt-reorder@0:1:2");
  EXPECT_EQ(f.kind, EmulatorFaultKind::kRdtReorder);
  EXPECT_EQ(f.fraction, 1.0);
  EXPECT_EQ(f.duration_s, 2.0);
  EXPECT_EQ(ParseEmulatorFault("sensor-stall@3").kind, EmulatorFaultKind::kSensorStall);
  EXPECT_EQ(ParseEmulatorFault("sensor-saturate@3:1").kind, EmulatorFaultKind::kSensorSaturate);
  f = ParseEmulatorFault("can-latency@0:2.5");
  EXPECT_EQ(f.kind, EmulatorFaultKind::kCanLatency);
  EXPECT_EQ(f.latency_ms, 2.5);
  f = ParseEmulatorFault("rdt-latency@0:20:1");
  EXPECT_EQ(f.kind, EmulatorFaultKind::kRdtLatency);
  EXPECT_EQ(f.latency_ms, 20.0);
  EXPECT_EQ(f.duration_s, 1.0);
}

TEST(EmulatorFaultTest, KindNamesRoundTrip) {
  for (int k = 0; k <= static_cast<int>(EmulatorFaultKind::kRdtLatency); ++k) {
    const auto kind = static_cast<EmulatorFaultKind>(k);
    const std::string name(EmulatorFaultKindName(kind));
    const char* args =
        kind == EmulatorFaultKind::kSdoAbort                                               ? ":6040"
        : kind == EmulatorFaultKind::kRdtDrop || kind == EmulatorFaultKind::kRdtReorder    ? ":0.5"
        : kind == EmulatorFaultKind::kCanLatency || kind == EmulatorFaultKind::kRdtLatency ? ":1"
                                                                                           : "";
    EXPECT_EQ(ParseEmulatorFault(name + "@0" + args).kind, kind) << name;
  }
}

TEST(EmulatorFaultTest, MalformedFaultsAreRefusedNamingWhatIsAllowed) {
  EXPECT_EQ(Refusal("heartbeat-stop"),
            "--fault 'heartbeat-stop': expected KIND@T[:ARGS] (e.g. heartbeat-stop@enable+2, "
            "rdt-drop@0:0.1)");
  EXPECT_EQ(Refusal("power-cut@1"),
            "--fault 'power-cut@1': unknown fault 'power-cut'; known: heartbeat-stop, emcy, "
            "sdo-silence, sdo-abort, rdt-drop, rdt-reorder, sensor-stall, sensor-saturate, "
            "can-latency, rdt-latency");
  EXPECT_EQ(Refusal("emcy@-1"), "--fault 'emcy@-1': T '-1' is not a number of seconds >= 0");
  EXPECT_EQ(Refusal("emcy@soon"), "--fault 'emcy@soon': T 'soon' is not a number of seconds >= 0");
  EXPECT_EQ(Refusal("emcy@enable+x"),
            "--fault 'emcy@enable+x': T 'x' is not a number of seconds >= 0");
  EXPECT_NE(Refusal("emcy@1:0").find("0x0000 is \"error reset\""), std::string::npos);
  EXPECT_NE(Refusal("emcy@1:0x10000").find("0x0001..0xFFFF"), std::string::npos);
  EXPECT_NE(Refusal("emcy@1:1000:2").find("too many arguments; emcy takes T[:CODE]"),
            std::string::npos);
  EXPECT_NE(Refusal("sdo-abort@1").find("missing INDEX"), std::string::npos);
  EXPECT_NE(Refusal("sdo-abort@1:0x16065").find("not an object index"), std::string::npos);
  EXPECT_NE(Refusal("sdo-abort@1:6065.100").find("not a sub-index"), std::string::npos);
  EXPECT_NE(Refusal("sdo-abort@1:6065:0").find("not an SDO abort code"), std::string::npos);
  EXPECT_NE(Refusal("rdt-drop@1").find("missing FRACTION"), std::string::npos);
  EXPECT_NE(Refusal("rdt-drop@1:1.5").find("not a number in (0, 1]"), std::string::npos);
  EXPECT_NE(Refusal("rdt-drop@1:0").find("not a number in (0, 1]"), std::string::npos);
  EXPECT_NE(Refusal("rdt-drop@1:0.1:0").find("DURATION '0' is not a number of seconds > 0"),
            std::string::npos);
  EXPECT_NE(Refusal("can-latency@1:20000").find("(0, 10000] ms"), std::string::npos);
  EXPECT_NE(Refusal("rdt-latency@1:2000").find("(0, 1000] ms"), std::string::npos);
  EXPECT_NE(Refusal("sensor-stall@1:2:3").find("too many arguments"), std::string::npos);
  EXPECT_NE(Refusal("sensor-stall@1:inf").find("DURATION"), std::string::npos);
}

}  // namespace
}  // namespace forcesync::emulation

namespace forcesync::emulation {
namespace {

// node=N, the last argument, picks one node for the EPOS2's faults; without it: every node.
TEST(EmulatorFaultTest, TheDrivesFaultsTakeANode) {
  EmulatorFault f = ParseEmulatorFault("heartbeat-stop@4:node=2");
  EXPECT_EQ(f.kind, EmulatorFaultKind::kHeartbeatStop);
  EXPECT_EQ(f.at_s, 4.0);
  EXPECT_EQ(f.node, std::uint8_t{2});
  EXPECT_FALSE(f.duration_s);
  f = ParseEmulatorFault("heartbeat-stop@enable+1:0.5:node=127");
  EXPECT_EQ(f.duration_s, 0.5);
  EXPECT_EQ(f.node, std::uint8_t{127});
  f = ParseEmulatorFault("sdo-abort@0:0x6065.00:0x06090031:node=1");
  EXPECT_EQ(f.object.index, 0x6065);
  EXPECT_EQ(f.abort_code, 0x06090031u);
  EXPECT_EQ(f.node, std::uint8_t{1});
  f = ParseEmulatorFault("can-latency@1:20:node=2");
  EXPECT_EQ(f.latency_ms, 20.0);
  EXPECT_EQ(f.node, std::uint8_t{2});
  f = ParseEmulatorFault("emcy@1:node=2");
  EXPECT_EQ(f.error_code, 0x1000);
  EXPECT_EQ(f.node, std::uint8_t{2});
  EXPECT_FALSE(ParseEmulatorFault("sdo-silence@1").node);
  EXPECT_TRUE(IsDriveFault(EmulatorFaultKind::kSdoSilence));
  EXPECT_FALSE(IsDriveFault(EmulatorFaultKind::kSensorStall));
}

TEST(EmulatorFaultTest, ABadNodeIsRefusedNamingWhatIsAllowed) {
  EXPECT_NE(Refusal("heartbeat-stop@4:node=0").find("node '0' is not a CANopen node id 1..127"),
            std::string::npos);
  EXPECT_NE(Refusal("heartbeat-stop@4:node=128").find("1..127"), std::string::npos);
  EXPECT_NE(Refusal("heartbeat-stop@4:node=x").find("node 'x'"), std::string::npos);
  EXPECT_NE(Refusal("heartbeat-stop@4:node=").find("node ''"), std::string::npos);
  const std::string box = Refusal("sensor-stall@1:node=2");
  EXPECT_NE(box.find("--fault 'sensor-stall@1:node=2': node= is for the EPOS2's faults"),
            std::string::npos)
      << box;
  // node= is the last argument only; elsewhere it is the kind's argument and refused as such.
  EXPECT_NE(Refusal("heartbeat-stop@4:node=2:1").find("too many arguments"), std::string::npos);
}

}  // namespace
}  // namespace forcesync::emulation
