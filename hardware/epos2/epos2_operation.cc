#include "hardware/epos2/epos2_operation.h"

#include <cstdio>

#include "hardware/epos2/epos2_drive.h"
#include "hardware/epos2/epos2_error_codes.h"
#include "hardware/epos2/epos2_objects.h"
#include "hardware/epos2/epos2_startup_sequence.h"

namespace forcesync::hardware::epos2 {

using canopen::NmtCommand;
using canopen::NmtState;
using canopen::SdoSequence;

namespace {

std::string Hex8(const char* what, std::int64_t found, std::uint32_t expected, const char* who) {
  char text[160];
  std::snprintf(text, sizeof text, "%s is 0x%08llX; %s 0x%08X", what,
                static_cast<unsigned long long>(found), who, expected);
  return text;
}

std::vector<SdoSequence::Item> WritesOf(const std::vector<canopen::SdoWriteStep>& writes) {
  std::vector<SdoSequence::Item> items;
  for (const canopen::SdoWriteStep& w : writes)
    items.push_back(
        SdoSequence::WriteAndReadBack(w.address, w.value, w.size, "start-up step: " + w.purpose));
  return items;
}

}  // namespace

std::string_view Epos2Operation::KindName(Kind kind) {
  switch (kind) {
    case Kind::kBootWait:
      return "boot wait";
    case Kind::kConfiguration:
      return "configuration";
    case Kind::kPdoMapping:
      return "PDO mapping";
    case Kind::kOperational:
      return "operational";
    case Kind::kEnable:
      return "enable";
    case Kind::kDisable:
      return "disable";
    case Kind::kFaultReset:
      return "fault reset";
  }
  return "?";
}

Epos2Operation::Epos2Operation(Epos2Drive& drive, Kind kind) : drive_(drive), kind_(kind) {}

Epos2Operation::~Epos2Operation() = default;

std::string Epos2Operation::What() const {
  switch (kind_) {
    case Kind::kEnable:
      return "enable (402 operation enabled)";
    case Kind::kDisable:
      return "disable (402 switch on disabled)";
    default:
      return "fault reset";
  }
}

void Epos2Operation::Fail(std::string why, std::uint32_t abort_code) {
  status_ = Status::kFailed;
  error_ = drive_.Where() + ": " + why;
  abort_code_ = abort_code;
}

void Epos2Operation::Begin(Clock::time_point now) {
  status_ = Status::kInProgress;
  error_.clear();
  abort_code_ = 0;
  const Epos2Config& c = drive_.config();
  canopen::CanOpenMaster& m = drive_.master_;
  switch (kind_) {
    case Kind::kBootWait:
      boots_ = m.node_status(c.node_id).boot_ups;
      deadline_ = now + c.boot_timeout;
      if (!m.SendNmt(NmtCommand::kResetCommunication, c.node_id))
        Fail("the transport refused the NMT reset communication command");
      break;
    case Kind::kConfiguration: {
      const Epos2UnitConfig& u = c.units;
      std::vector<SdoSequence::Item> items{
          SdoSequence::Read(object::kDeviceType, false,
                            [](std::int64_t v) {
                              return v == kEpos2DeviceType
                                         ? std::string()
                                         : Hex8("device type (0x1000:00)", v, kEpos2DeviceType,
                                                "an EPOS2 reports") +
                                               " (CiA 402 servo drive)";
                            }),
          SdoSequence::Read(object::kVendorId, false,
                            [](std::int64_t v) {
                              return v == kMaxonVendorId ? std::string()
                                                         : Hex8("vendor id (0x1018:01)", v,
                                                                kMaxonVendorId, "maxon's is");
                            }),
          SdoSequence::Read(object::kEncoderPulseNumber, false, [&u](std::int64_t v) {
            return v == u.encoder_lines_per_revolution
                       ? std::string()
                       : "encoder resolution (0x2210:01) is " + std::to_string(v) +
                             " lines per revolution on the drive, but the configuration says " +
                             std::to_string(u.encoder_lines_per_revolution) +
                             " (set the same value in both)";
          })};
      for (SdoSequence::Item& w : WritesOf(Epos2ConfigurationWrites(c, m.config().node_id)))
        items.push_back(std::move(w));
      sequence_ = std::make_unique<SdoSequence>(m, c.node_id, std::move(items));
      sequence_->Begin(now);
      break;
    }
    case Kind::kPdoMapping:
      sequence_ = std::make_unique<SdoSequence>(m, c.node_id, WritesOf(Epos2PdoWrites(c)));
      sequence_->Begin(now);
      break;
    case Kind::kOperational:
      deadline_ = now + c.boot_timeout;
      if (!m.SendNmt(NmtCommand::kStart, c.node_id))
        Fail("the transport refused the NMT start command");
      break;
    case Kind::kEnable:
    case Kind::kDisable:
    case Kind::kFaultReset:
      if (kind_ == Kind::kFaultReset) drive_.fault_reset_pending_ = true;
      transition_requested_ = false;
      next_cycle_ = now;
      deadline_ = now + c.state_transition_timeout + std::chrono::milliseconds(100);
      break;
  }
}

Epos2Operation::Status Epos2Operation::Step(Clock::time_point now) {
  if (status_ != Status::kInProgress) return status_;
  const Epos2Config& c = drive_.config();
  canopen::CanOpenMaster& m = drive_.master_;
  switch (kind_) {
    case Kind::kBootWait:
      if (m.node_status(c.node_id).boot_ups > boots_)
        status_ = Status::kDone;
      else if (now >= deadline_)
        Fail("no boot-up message within " + std::to_string(c.boot_timeout.count()) +
             " ms after NMT reset communication (check power, wiring, bitrate and node id)");
      break;
    case Kind::kConfiguration:
    case Kind::kPdoMapping:
      switch (sequence_->Step(now)) {
        case SdoSequence::Status::kDone:
          status_ = Status::kDone;
          break;
        case SdoSequence::Status::kFailed:
          Fail(sequence_->error(), sequence_->abort_code());
          break;
        default:
          break;
      }
      break;
    case Kind::kOperational:
      if (m.node_status(c.node_id).nmt_state == NmtState::kOperational) {
        drive_.ForgetFeedback();
        status_ = Status::kDone;
      } else if (now >= deadline_) {
        Fail("its heartbeat did not report operational within " +
             std::to_string(c.boot_timeout.count()) + " ms after NMT start");
      }
      break;
    case Kind::kEnable:
    case Kind::kDisable:
    case Kind::kFaultReset:
      return StepTransition(now);
  }
  return status_;
}

void Epos2Operation::RequestTransition(Clock::time_point now) {
  switch (kind_) {
    case Kind::kEnable:
      drive_.RequestOperationEnabled(now);
      break;
    default: {
      const Cia402State s = drive_.feedback().state;
      if (drive_.fault_reset_pending_ || s == Cia402State::kFault ||
          s == Cia402State::kFaultReactionActive)
        drive_.RequestFaultReset(now);
      else
        drive_.RequestDisableVoltage(now);
    }
  }
  transition_requested_ = true;
  deadline_ = now + drive_.config().state_transition_timeout + std::chrono::milliseconds(100);
}

// One cycle of a 402 operation, as the drive's state change needs it: the drive's answer to the
// last SYNC is read (Update), then, at each cycle's time, the hold setpoint and the next SYNC.
Epos2Operation::Status Epos2Operation::StepTransition(Clock::time_point now) {
  drive_.Update(now);
  const Epos2Feedback& fb = drive_.feedback();
  if (!transition_requested_ && fb.motion_count > 0 && fb.status_count > 0) {
    RequestTransition(now);
    drive_.Update(now);
  }
  const Epos2Transition& t = drive_.transition();
  if (transition_requested_ && t.status != Epos2Transition::Status::kInProgress) {
    if (t.status == Epos2Transition::Status::kSucceeded) {
      status_ = Status::kDone;
    } else {
      std::string emcy;
      const auto& st = drive_.master_.node_status(drive_.node_id());
      if (st.emcy_count > 0)
        emcy = "; last " + canopen::Describe(st.last_emcy, &Epos2ErrorCodeText);
      Fail(What() + " failed: " + t.failure + " (state: " + std::string(Cia402StateName(fb.state)) +
           ")" + emcy);
    }
    return status_;
  }
  if (now > deadline_) {
    const std::string state = fb.status_count > 0
                                  ? std::string(Cia402StateName(fb.state))
                                  : std::string("unknown (no TPDO2 with the statusword received)");
    const std::string what =
        transition_requested_
            ? What()
            : What() + " (waiting for the first TPDO1 and TPDO2: is the node operational?)";
    Fail(what + " did not complete within " +
         std::to_string(
             (drive_.config().state_transition_timeout + std::chrono::milliseconds(100)).count()) +
         " ms; drive state: " + state);
    return status_;
  }
  if (now >= next_cycle_) {
    if (!t.failure[0]) drive_.SendHoldSetpoint();
    drive_.master_.SendSync();
    next_cycle_ += drive_.config().startup_sync_period;
    if (next_cycle_ < now) next_cycle_ = now;
  }
  return status_;
}

Epos2Operation::Clock::time_point Epos2Operation::wake_at() const {
  if (status_ != Status::kInProgress) return Clock::time_point::max();
  switch (kind_) {
    case Kind::kEnable:
    case Kind::kDisable:
    case Kind::kFaultReset:
      return std::min(next_cycle_, deadline_);
    case Kind::kConfiguration:
    case Kind::kPdoMapping:
      return Clock::time_point::max();  // the SDO client's timeout is the master's deadline
    default:
      return deadline_;
  }
}

}  // namespace forcesync::hardware::epos2
