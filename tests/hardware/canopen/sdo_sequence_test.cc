// SdoSequence against a node played in the test's own loop by canopen::SdoServer on an
// ObjectDictionary (a VirtualCanBus between them): the transfers go one after the other, each
// step never waits, the first failure names the object and ends the sequence.

#include "hardware/canopen/sdo_sequence.h"

#include <gtest/gtest.h>

#include "hardware/can/virtual_can_bus.h"
#include "hardware/canopen/sdo_server.h"
#include "tests/hardware/canopen/test_frames.h"

namespace forcesync::hardware::canopen {
namespace {

using test::Hex;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

class SdoSequenceTest : public ::testing::Test {
 protected:
  SdoSequenceTest() {
    od_.Add({0x1000, 0}, "Device Type", DataType::kUnsigned32, Access::kConst, 0x00020192);
    od_.AddString({0x1008, 0}, "Manufacturer Device Name", "EPOS2 70/10");
    od_.Add({0x6065, 0}, "Max Following Error", DataType::kUnsigned32, Access::kReadWrite, 2000);
    od_.Add({0x6041, 0}, "Statusword", DataType::kUnsigned16, Access::kReadOnly, 0x0140);
    master_.AddNode(3, milliseconds(0));
  }
  // One pass of the test's loop: the node answers what came, the master polls, the sequence
  // steps. `serve` false: the node is silent.
  SdoSequence::Status Pass(SdoSequence& s, bool serve = true) {
    can::CanFrame f, response;
    while (serve && node_end_->Receive(&f, std::chrono::microseconds(0))) {
      requests_.push_back(f);
      if (sdo_.HandleRequest(f, Clock::now(), &response)) node_end_->Send(response);
    }
    master_.Poll(Clock::now());
    return s.Step(Clock::now());
  }
  SdoSequence::Status RunToEnd(SdoSequence& s, bool serve = true) {
    s.Begin(Clock::now());
    const auto until = Clock::now() + milliseconds(2000);
    SdoSequence::Status st = s.Step(Clock::now());
    while (st == SdoSequence::Status::kInProgress && Clock::now() < until) {
      master_.RunUntil(Clock::now() + milliseconds(1));
      st = Pass(s, serve);
    }
    return st;
  }

  can::VirtualCanBus bus_;
  std::unique_ptr<can::CanTransport> master_end_ = bus_.Connect("master");
  std::unique_ptr<can::CanTransport> node_end_ = bus_.Connect("node");
  CanOpenMaster master_{*master_end_,
                        {.heartbeat_period = milliseconds(0), .sdo_timeout = milliseconds(50)}};
  ObjectDictionary od_;
  SdoServer sdo_{od_, 3};
  std::vector<can::CanFrame> requests_;
};

TEST_F(SdoSequenceTest, ReadsChecksWritesAndReadsBackOneAfterTheOther) {
  std::int64_t checked = 0;
  SdoSequence s(master_, 3,
                {SdoSequence::Read({0x1000, 0}, false,
                                   [&](std::int64_t v) {
                                     checked = v;
                                     return std::string();
                                   }),
                 SdoSequence::WriteAndReadBack({0x6065, 0}, 1592, 4, "max following error"),
                 SdoSequence::ReadString({0x1008, 0})});
  EXPECT_EQ(s.status(), SdoSequence::Status::kIdle);
  ASSERT_EQ(RunToEnd(s), SdoSequence::Status::kDone) << s.error();
  EXPECT_EQ(checked, 0x00020192);
  EXPECT_EQ(s.value(0), 0x00020192);
  EXPECT_EQ(s.value(1), 1592);
  EXPECT_EQ(s.text(2), "EPOS2 70/10");
  EXPECT_EQ(s.steps_done(), 3u);
  EXPECT_EQ(od_.Get({0x6065, 0}), 1592);
  // In order, one at a time: the upload, the download and its read-back, the string's initiate
  // and its two segments.
  ASSERT_EQ(requests_.size(), 6u);
  EXPECT_EQ(requests_[0], Hex(0x603, "40 00 10 00 00 00 00 00"));
  EXPECT_EQ(requests_[1], Hex(0x603, "23 65 60 00 38 06 00 00"));
  EXPECT_EQ(requests_[2], Hex(0x603, "40 65 60 00 00 00 00 00"));
  EXPECT_EQ(requests_[3], Hex(0x603, "40 08 10 00 00 00 00 00"));
}

TEST_F(SdoSequenceTest, AStepNeverWaitsForTheNode) {
  SdoSequence s(master_, 3, {SdoSequence::Read({0x1000, 0})});
  s.Begin(Clock::now());
  // Nothing answers yet: every step returns at once, the request sent once.
  for (int i = 0; i < 5; ++i) EXPECT_EQ(s.Step(Clock::now()), SdoSequence::Status::kInProgress);
  can::CanFrame f;
  ASSERT_TRUE(node_end_->Receive(&f, milliseconds(100)));
  EXPECT_FALSE(node_end_->Receive(&f, std::chrono::microseconds(0)));
}

TEST_F(SdoSequenceTest, TheFirstFailureNamesTheObjectAndEndsIt) {
  SdoSequence s(master_, 3,
                {SdoSequence::WriteAndReadBack({0x6041, 0}, 6, 2, "start-up step: a statusword"),
                 SdoSequence::Read({0x1000, 0})});
  ASSERT_EQ(RunToEnd(s), SdoSequence::Status::kFailed);
  EXPECT_EQ(s.abort_code(), 0x06010002u);
  EXPECT_EQ(s.error(),
            "SDO download to node 3, object 0x6041:00: aborted by the server with 0x06010002 "
            "(attempt to write a read only object) (start-up step: a statusword)");
  EXPECT_EQ(s.steps_done(), 0u);
  EXPECT_EQ(requests_.size(), 1u);  // the read was never sent
}

TEST_F(SdoSequenceTest, ACheckAndAReadBackCanRefuseAValue) {
  SdoSequence refused(master_, 3, {SdoSequence::Read({0x1000, 0}, false, [](std::int64_t) {
                        return std::string("not the drive this rig was made for");
                      })});
  ASSERT_EQ(RunToEnd(refused), SdoSequence::Status::kFailed);
  EXPECT_EQ(refused.error(), "not the drive this rig was made for");
  // A device that keeps another value than the one written.
  od_.set_written_hook([this](const ObjectEntry& e) { od_.Set(e.address, 1000); });
  SdoSequence differs(master_, 3,
                      {SdoSequence::WriteAndReadBack({0x6065, 0}, 1592, 4, "following error")});
  ASSERT_EQ(RunToEnd(differs), SdoSequence::Status::kFailed);
  EXPECT_EQ(differs.error(), "0x6065:00 (following error) read back 0x3E8 after writing 0x638");
}

TEST_F(SdoSequenceTest, ASilentNodeTimesOutOnTheMastersSdoTimeout) {
  SdoSequence s(master_, 3, {SdoSequence::Read({0x1000, 0})});
  ASSERT_EQ(RunToEnd(s, /*serve=*/false), SdoSequence::Status::kFailed);
  EXPECT_NE(s.error().find("node 3, object 0x1000:00: timed out"), std::string::npos) << s.error();
}

TEST_F(SdoSequenceTest, ATransferLeftByAnotherIsWaitedOutFirst) {
  // An upload the sequence did not start (an abandoned one): not answered, it times out.
  master_.sdo(3).StartUpload({0x6041, 0}, milliseconds(50), Clock::now());
  can::CanFrame f;
  ASSERT_TRUE(node_end_->Receive(&f, milliseconds(100)));  // swallowed: never answered
  SdoSequence s(master_, 3, {SdoSequence::Read({0x1000, 0})});
  s.Begin(Clock::now());
  EXPECT_EQ(s.Step(Clock::now()), SdoSequence::Status::kInProgress);
  EXPECT_FALSE(node_end_->Receive(&f, std::chrono::microseconds(0)));  // nothing sent yet
  // Once it timed out, the sequence's own transfer goes and succeeds.
  ASSERT_EQ(RunToEnd(s), SdoSequence::Status::kDone) << s.error();
  EXPECT_EQ(s.value(0), 0x00020192);
}

}  // namespace
}  // namespace forcesync::hardware::canopen
