#include "hardware/can/can_uri.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace forcesync::hardware::can {
namespace {

using ::testing::HasSubstr;

// The message ParseCanUri throws for `uri` (fails the test if it does not throw).
std::string ErrorOf(const std::string& uri) {
  try {
    ParseCanUri(uri);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << uri << " was accepted";
  return {};
}

TEST(CanUriTest, SocketCan) {
  const CanUri uri = ParseCanUri("socketcan:can0");
  EXPECT_EQ(uri.scheme, CanScheme::kSocketCan);
  EXPECT_EQ(uri.device, "can0");
  EXPECT_EQ(uri.text, "socketcan:can0");
}

TEST(CanUriTest, SlcanWithDefaultsAndOptions) {
  CanUri uri = ParseCanUri("slcan:/dev/ttyACM0");
  EXPECT_EQ(uri.scheme, CanScheme::kSlcan);
  EXPECT_EQ(uri.device, "/dev/ttyACM0");
  EXPECT_EQ(uri.bitrate, 1000000u);
  EXPECT_EQ(uri.tty_baud, 0u);
  uri = ParseCanUri("slcan:/dev/ttyUSB1?bitrate=125000&tty_baud=115200");
  EXPECT_EQ(uri.device, "/dev/ttyUSB1");
  EXPECT_EQ(uri.bitrate, 125000u);
  EXPECT_EQ(uri.tty_baud, 115200u);
}

TEST(CanUriTest, CannelloniWithDefaultsAndOptions) {
  CanUri uri = ParseCanUri("cannelloni:127.0.0.1:20000");
  EXPECT_EQ(uri.scheme, CanScheme::kCannelloni);
  EXPECT_EQ(uri.host, "127.0.0.1");
  EXPECT_EQ(uri.port, 20000);
  EXPECT_EQ(uri.local_port, 20000);  // cannelloni's symmetric default
  EXPECT_FALSE(uri.batch);
  uri = ParseCanUri("cannelloni:192.168.7.2:20000?local=20001&batch=on");
  EXPECT_EQ(uri.host, "192.168.7.2");
  EXPECT_EQ(uri.local_port, 20001);
  EXPECT_TRUE(uri.batch);
  EXPECT_FALSE(uri.accept_any_source_port);  // accept=peer: HOST:PORT only
  EXPECT_EQ(ParseCanUri("cannelloni:127.0.0.1:1?local=0").local_port, 0);
  EXPECT_TRUE(ParseCanUri("cannelloni:127.0.0.1:1?accept=host").accept_any_source_port);
  EXPECT_FALSE(ParseCanUri("cannelloni:127.0.0.1:1?accept=peer").accept_any_source_port);
}

TEST(CanUriTest, SlcanBitrateTable) {
  EXPECT_EQ(SlcanBitrateCode(10000), '0');
  EXPECT_EQ(SlcanBitrateCode(125000), '4');
  EXPECT_EQ(SlcanBitrateCode(800000), '7');
  EXPECT_EQ(SlcanBitrateCode(1000000), '8');
  EXPECT_EQ(SlcanBitrateCode(83333), 0);
  EXPECT_EQ(SlcanBitrateOfCode('5'), 250000u);
  EXPECT_EQ(SlcanBitrateOfCode('9'), 0u);
}

TEST(CanUriTest, UnknownOrMissingScheme) {
  std::string e = ErrorOf("vcan:can0");
  EXPECT_THAT(e, HasSubstr("\"vcan:can0\""));
  EXPECT_THAT(e, HasSubstr("unknown scheme \"vcan\""));
  EXPECT_THAT(e, HasSubstr("socketcan:IFACE"));
  EXPECT_THAT(e, HasSubstr("cannelloni:HOST:PORT"));
  EXPECT_THAT(ErrorOf("/dev/ttyACM0"), HasSubstr("no scheme"));
}

TEST(CanUriTest, MissingDeviceOrInterface) {
  EXPECT_THAT(ErrorOf("socketcan:"), HasSubstr("missing interface name"));
  EXPECT_THAT(ErrorOf("slcan:"), HasSubstr("missing device"));
  EXPECT_THAT(ErrorOf("slcan:?bitrate=125000"), HasSubstr("missing device"));
  EXPECT_THAT(ErrorOf("socketcan:averyveryverylongname"), HasSubstr("longer than 15"));
  EXPECT_THAT(ErrorOf("socketcan:can/0"), HasSubstr("'/'"));
}

TEST(CanUriTest, BadBitrateNamesTheAllowedOnes) {
  const std::string e = ErrorOf("slcan:/dev/ttyACM0?bitrate=83333");
  EXPECT_THAT(e, HasSubstr("bitrate 83333 is not an SLCAN bitrate"));
  EXPECT_THAT(e, HasSubstr("10000 (S0)"));
  EXPECT_THAT(e, HasSubstr("1000000 (S8)"));
  EXPECT_THAT(ErrorOf("slcan:/dev/ttyACM0?bitrate=fast"), HasSubstr("bitrate fast"));
  EXPECT_THAT(ErrorOf("slcan:/dev/ttyACM0?tty_baud=12345"), HasSubstr("tty_baud 12345"));
}

TEST(CanUriTest, BadHostOrPort) {
  EXPECT_THAT(ErrorOf("cannelloni:127.0.0.1"), HasSubstr("expected HOST:PORT"));
  EXPECT_THAT(ErrorOf("cannelloni:localhost:20000"),
              HasSubstr("\"localhost\" is not a numeric IPv4 address"));
  EXPECT_THAT(ErrorOf("cannelloni:127.0.0.1:"), HasSubstr("missing port"));
  EXPECT_THAT(ErrorOf("cannelloni:127.0.0.1:0"), HasSubstr("\"0\" is not a UDP port 1..65535"));
  EXPECT_THAT(ErrorOf("cannelloni:127.0.0.1:65536"), HasSubstr("\"65536\" is not a UDP port"));
  EXPECT_THAT(ErrorOf("cannelloni:127.0.0.1:20x0"), HasSubstr("\"20x0\""));
  EXPECT_THAT(ErrorOf("cannelloni:127.0.0.1:20000?local=70000"), HasSubstr("local port \"70000\""));
  EXPECT_THAT(ErrorOf("cannelloni:127.0.0.1:20000?batch=yes"), HasSubstr("allowed: on, off"));
}

TEST(CanUriTest, QueryErrors) {
  std::string e = ErrorOf("slcan:/dev/ttyACM0?baud=115200");
  EXPECT_THAT(e, HasSubstr("unknown query key \"baud\""));
  EXPECT_THAT(e, HasSubstr("allowed: bitrate, tty_baud"));
  EXPECT_THAT(ErrorOf("cannelloni:127.0.0.1:20000?remote=1"),
              HasSubstr("allowed: local, batch, accept"));
  EXPECT_THAT(ErrorOf("cannelloni:127.0.0.1:20000?accept=any"),
              HasSubstr("accept \"any\"; allowed: peer (datagrams from HOST:PORT only), host"));
  EXPECT_THAT(ErrorOf("socketcan:can0?bitrate=500000"), HasSubstr("socketcan: takes no options"));
  EXPECT_THAT(ErrorOf("slcan:/dev/ttyACM0?bitrate=125000&bitrate=500000"),
              HasSubstr("\"bitrate\" repeated"));
  EXPECT_THAT(ErrorOf("slcan:/dev/ttyACM0?bitrate"), HasSubstr("not key=value"));
  EXPECT_THAT(ErrorOf("slcan:/dev/ttyACM0?bitrate="), HasSubstr("not key=value"));
  EXPECT_THAT(ErrorOf("slcan:/dev/ttyACM0?"), HasSubstr("empty query"));
  EXPECT_THAT(ErrorOf("slcan:/dev/ttyACM0?bitrate=125000&"), HasSubstr("not key=value"));
}

}  // namespace
}  // namespace forcesync::hardware::can
