#include "hardware/rig/joint_rig_config.h"

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>

#include "tests/support/no_sockets.h"

namespace forcesync::hardware::rig {
namespace {

bool Mentions(const std::vector<std::string>& problems, const std::string& text) {
  return std::any_of(problems.begin(), problems.end(),
                     [&](const std::string& p) { return p.find(text) != std::string::npos; });
}

JointRigConfig Complete() {
  JointRigConfig c;
  for (const auto& [k, v] :
       std::vector<std::pair<std::string, std::string>>{{"can.uri", "cannelloni:127.0.0.1:20000"},
                                                        {"epos2.encoder_lines", "500"},
                                                        {"epos2.gear_ratio", "50"},
                                                        {"epos2.torque_constant", "0.0259"},
                                                        {"epos2.gear_efficiency", "0.8"},
                                                        {"epos2.continuous_current_limit", "3"},
                                                        {"epos2.output_current_limit", "6"},
                                                        {"epos2.max_following_error", "0.1"},
                                                        {"epos2.max_velocity", "3"},
                                                        {"epos2.quick_stop_deceleration", "30"},
                                                        {"netft.address", "127.0.0.1"},
                                                        {"sensor_to_joint.sign", "-1"},
                                                        {"limits.angle_min", "-0.3"},
                                                        {"limits.angle_max", "0.6"},
                                                        {"limits.velocity", "2"},
                                                        {"limits.braking_deceleration", "20"},
                                                        {"limits.current", "5"},
                                                        {"limits.contact_lever_arm", "0.05"},
                                                        {"limits.setpoint_rate", "2"},
                                                        {"limits.sensor_age", "0.005"}})
    c.SetValue(k, v);
  return c;
}

TEST(JointRigConfig, AFreshConfigNamesEveryValueTheIntegratorMustGive) {
  const std::vector<std::string> p = JointRigConfig{}.Problems();
  for (const char* key :
       {"can.uri is missing", "epos2.encoder_lines is missing", "epos2.gear_ratio is missing",
        "epos2.torque_constant is missing", "epos2.gear_efficiency is missing",
        "epos2.continuous_current_limit is missing", "epos2.output_current_limit is missing",
        "epos2.max_following_error is missing", "epos2.max_velocity is missing",
        "epos2.quick_stop_deceleration is missing", "netft.address is missing",
        "sensor_to_joint.sign is missing", "limits.angle_min is missing",
        "limits.velocity is missing", "limits.braking_deceleration is missing",
        "limits.current is missing", "limits.contact_lever_arm is missing",
        "limits.setpoint_rate is missing", "limits.sensor_age is missing"})
    EXPECT_TRUE(Mentions(p, key)) << key;
  EXPECT_FALSE(Mentions(p, "limits.contact_force"));  // ISO/TS 15066's default
}

TEST(JointRigConfig, ACompleteConfigHasNoProblems) {
  const std::vector<std::string> p = Complete().Problems();
  EXPECT_TRUE(p.empty()) << p.front();
}

TEST(JointRigConfig, BadValuesAreRefusedNamingTheKeyAndWhatIsAllowed) {
  JointRigConfig c;
  auto message = [&](const char* key, const char* value) {
    try {
      c.SetValue(key, value);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(
      message("limits.velocty", "1").find("unknown key 'limits.velocty'; known keys: can.uri"),
      std::string::npos);
  EXPECT_NE(message("can.uri", "can0").find("can.uri: CAN URI \"can0\""), std::string::npos);
  EXPECT_NE(message("netft.address", "localhost").find("not a numeric IPv4 address"),
            std::string::npos);
  EXPECT_NE(message("epos2.node_id", "200").find("allowed: a whole number from 1 to 127"),
            std::string::npos);
  EXPECT_NE(message("epos2.heartbeat_period", "0.0105").find("a whole number of milliseconds"),
            std::string::npos);
  EXPECT_NE(message("realtime.pacing", "fast").find("'fast' is unknown; allowed: clock, sync"),
            std::string::npos);
  EXPECT_NE(message("limits.velocity", "fast").find("limits.velocity: 'fast' is not a number"),
            std::string::npos);
  // The spellings of a boolean are the key system's, as everywhere.
  EXPECT_EQ(message("realtime.lock_memory", "on"), "accepted");
  EXPECT_EQ(message("realtime.lock_memory", "no"), "accepted");
  EXPECT_NE(message("realtime.lock_memory", "maybe").find("true | false (also yes | no"),
            std::string::npos);
  // inf parses, as for every key, and the key's range refuses it where the value is checked.
  EXPECT_EQ(message("limits.velocity", "inf"), "accepted");
  EXPECT_TRUE(Mentions(c.Problems(),
                       "limits.velocity = inf is out of range; allowed: finite "
                       "rad/s"));
  EXPECT_NE(message("sensor_to_joint.axis", "w").find("allowed: x, y, z"), std::string::npos);
}

TEST(JointRigConfig, WrongSignsAndInconsistentLimitsAreProblems) {
  JointRigConfig c = Complete();
  c.SetValue("limits.velocity", "-2");
  c.SetValue("limits.braking_deceleration", "40");  // the drive brakes at 30
  c.SetValue("sensor_to_joint.sign", "2");
  const std::vector<std::string> p = c.Problems();
  EXPECT_TRUE(Mentions(p, "limits.velocity = -2 is not allowed: it must be finite and > 0"));
  EXPECT_TRUE(Mentions(p,
                       "limits.braking_deceleration = 40 rad/s^2 is above "
                       "epos2.quick_stop_deceleration = 30"));
  EXPECT_TRUE(Mentions(p, "sensor_to_joint.sign = 2 is not allowed: +1 or -1"));
  JointRigConfig d = Complete();
  d.SetValue("epos2.output_current_limit", "9");  // > 2 × continuous
  EXPECT_TRUE(Mentions(d.Problems(), "epos2: output_current_limit_a = 9 is not allowed"));
}

TEST(JointRigConfig, ADriveWithTheMastersNodeIdIsAProblem) {
  JointRigConfig c = Complete();
  c.SetValue("can.master_node_id", "127");
  c.SetValue("epos2.node_id", "127");
  EXPECT_TRUE(Mentions(c.Problems(),
                       "epos2.node_id = 127 is not allowed: it is can.master_node_id, the master's "
                       "own node id on the bus"));
  c.SetValue("can.master_node_id", "126");
  EXPECT_TRUE(c.Problems().empty()) << c.Problems().front();
}

// An address that cannot be one device's is refused by Problems() alone: run where socket(2)
// kills the process, so that nothing is even tried towards it.
TEST(JointRigConfig, AnAddressThatCannotBeTheDevicesIsAProblemFoundWithoutASocket) {
  struct Case {
    const char* key;
    const char* value;
    const char* expected;
  };
  const Case cases[] = {
      {"netft.address", "0.0.0.0",
       "netft.address = 0.0.0.0 is not allowed: an unspecified address (0.0.0.0/8"},
      {"netft.address", "0.1.2.3", "netft.address = 0.1.2.3 is not allowed: an unspecified"},
      {"netft.address", "224.0.0.1",
       "netft.address = 224.0.0.1 is not allowed: a multicast address (224.0.0.0/4"},
      {"netft.address", "239.255.255.250", "a multicast address (224.0.0.0/4"},
      {"netft.address", "255.255.255.255",
       "netft.address = 255.255.255.255 is not allowed: the broadcast address"},
      {"netft.address", "240.0.0.1", "a reserved address (240.0.0.0/4)"},
      {"can.uri", "cannelloni:224.1.2.3:20000",
       "can.uri = cannelloni:224.1.2.3:20000 is not allowed: its host 224.1.2.3 is a multicast"},
      {"can.uri", "cannelloni:0.0.0.0:20000", "its host 0.0.0.0 is an unspecified address"},
  };
  // The filter works: a socket() in the child ends it.
  ASSERT_EQ(test::RunWithoutSockets([] { return ::socket(AF_INET, SOCK_DGRAM, 0) >= 0 ? 0 : 2; }),
            1000 + SIGSYS);
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.key) + " = " + c.value);
    const int status = test::RunWithoutSockets([&] {
      JointRigConfig config = Complete();
      config.SetValue(c.key, c.value);
      return Mentions(config.Problems(), c.expected) ? 0 : 1;
    });
    EXPECT_EQ(status, 0) << (status == 1000 + SIGSYS ? "a socket was made" : "not refused so");
  }
  // Unicast addresses (the loopback's, a private network's) pass.
  for (const char* address : {"127.0.0.1", "192.168.1.1", "10.0.0.255"}) {
    JointRigConfig config = Complete();
    config.SetValue("netft.address", address);
    const std::vector<std::string> p = config.Problems();
    EXPECT_TRUE(p.empty()) << address << ": " << p.front();
  }
}

TEST(JointRigConfig, KeysListEveryKeyWithItsValue) {
  const JointRigConfig c = Complete();
  const auto keys = c.Keys();
  auto find = [&](const std::string& k) {
    return std::find_if(keys.begin(), keys.end(), [&](const auto& i) { return i.key == k; });
  };
  ASSERT_NE(find("limits.contact_force"), keys.end());
  EXPECT_EQ(find("limits.contact_force")->value, "140");
  EXPECT_EQ(find("epos2.gear_ratio")->value, "50");
  EXPECT_TRUE(find("can.uri")->required);
  EXPECT_TRUE(JointRigConfig::IsKey("stop.ramp"));
  EXPECT_FALSE(JointRigConfig::IsKey("impedance.c_d"));
  for (const auto& k : keys) {
    const std::string section = k.key.substr(0, k.key.find('.'));
    const auto s = JointRigConfig::Sections();
    EXPECT_NE(std::find(s.begin(), s.end(), section), s.end()) << k.key;
  }
}

// What every robot's rig shares: a config whose drive, limits and mapping are unset (an arm's,
// whose joints have their own) has no common problems once its bus and sensor are given; an
// unset can.uri and the rules between the common keys are named.
TEST(JointRigConfig, CommonProblemsIgnoreTheDriveTheLimitsAndTheMappingButNotTheBus) {
  JointRigConfig c;
  c.SetValue("can.uri", "cannelloni:127.0.0.1:20000");
  c.SetValue("netft.address", "127.0.0.1");
  EXPECT_TRUE(c.CommonProblems().empty()) << c.CommonProblems().front();
  // The whole config still misses the drive's, the limits' and the mapping's values.
  const std::vector<std::string> all = c.Problems();
  EXPECT_TRUE(Mentions(all, "epos2.encoder_lines is missing"));
  EXPECT_TRUE(Mentions(all, "limits.velocity is missing"));
  EXPECT_TRUE(Mentions(all, "sensor_to_joint.sign is missing"));
  // Wrong values there are not the common part's either.
  c.SetValue("limits.velocity", "-2");
  c.SetValue("sensor_to_joint.sign", "2");
  EXPECT_TRUE(c.CommonProblems().empty()) << c.CommonProblems().front();

  JointRigConfig no_bus;
  no_bus.SetValue("netft.address", "127.0.0.1");
  const std::vector<std::string> p = no_bus.CommonProblems();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("can.uri is missing"), std::string::npos) << p[0];

  // A rule between the common keys: fewer tare ticks than the tare needs.
  c.SetValue("tare.duration", "0.05");
  c.SetValue("tare.min_samples", "100");
  EXPECT_TRUE(Mentions(c.CommonProblems(),
                       "tare.duration = 0.05 s gives fewer ticks than "
                       "tare.min_samples = 100"));
}

TEST(ReachabilityProblems, AMissingSlcanDeviceIsNamedBeforeAnythingIsOpened) {
  JointRigConfig c = Complete();
  c.SetValue("can.uri", "slcan:/dev/no-such-adapter-for-forcesync?bitrate=1000000");
  const auto p = ReachabilityProblems(c, false);
  EXPECT_TRUE(
      Mentions(p, "can.uri: /dev/no-such-adapter-for-forcesync: No such file or directory"));
  c.SetValue("can.uri", "slcan:/etc/hostname");
  EXPECT_TRUE(Mentions(ReachabilityProblems(c, false), "is not a character device"));
  c.SetValue("can.uri", "socketcan:nocan7");
  EXPECT_TRUE(Mentions(ReachabilityProblems(c, false), "no network interface \"nocan7\""));
}

TEST(ReachabilityProblems, ANetFtThatDoesNotAnswerIsUnreachable) {
  // A UDP port on 127.0.0.1 with nothing behind it: the streaming request comes back as ICMP
  // port unreachable.
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);  // the port is now free: nothing listens
  JointRigConfig c = Complete();
  c.SetValue("netft.port", std::to_string(ntohs(a.sin_port)));
  c.SetValue("netft.start_timeout", "0.3");
  const auto p = ReachabilityProblems(c, true);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("netft.address: no record from the Net F/T at 127.0.0.1:"), std::string::npos)
      << p[0];
  EXPECT_TRUE(ReachabilityProblems(c, false).empty());  // a route exists; only the probe fails
}

}  // namespace
}  // namespace forcesync::hardware::rig
