#include "hardware/epos2/epos2_drive.h"

#include <cmath>

#include "hardware/canopen/cob_id.h"
#include "hardware/canopen/data_type.h"
#include "hardware/epos2/epos2_objects.h"

namespace forcesync::hardware::epos2 {

namespace {
using canopen::NmtCommand;

const Epos2Config& Checked(const Epos2Config& c, const canopen::CanOpenMaster& master) {
  Validate(c);
  const auto& m = master.config();
  if (m.heartbeat_period.count() == 0)
    throw std::invalid_argument(
        "Epos2Drive node " + std::to_string(c.node_id) +
        ": the master produces no heartbeat (heartbeat_period = 0), so the drive could not fault "
        "when the master dies; give the master a heartbeat period below master_heartbeat_timeout "
        "(" +
        std::to_string(c.master_heartbeat_timeout.count()) + " ms)");
  if (m.heartbeat_period >= c.master_heartbeat_timeout)
    throw std::invalid_argument(
        "Epos2Drive node " + std::to_string(c.node_id) +
        ": master_heartbeat_timeout = " + std::to_string(c.master_heartbeat_timeout.count()) +
        " ms is not allowed; it must exceed the master's heartbeat period (" +
        std::to_string(m.heartbeat_period.count()) + " ms)");
  return c;
}
}  // namespace

Epos2Drive::Epos2Drive(canopen::CanOpenMaster& master, const Epos2Config& config)
    : master_(master),
      config_(Checked(config, master)),
      units_(config.units),
      layout_(config.node_id, config.mode, config.status_every_n_syncs) {
  const canopen::DataType t = SetpointObject(config.mode).type;
  setpoint_min_ = canopen::DataTypeMin(t);
  setpoint_max_ = canopen::DataTypeMax(t);
  if (!master_.has_node(config.node_id))
    master_.AddNode(config.node_id, config.drive_heartbeat_timeout);
  master_.SubscribePdo(layout_.motion_tpdo().communication.cob_id & 0x7FF, this);
  master_.SubscribePdo(layout_.status_tpdo().communication.cob_id & 0x7FF, this);
}

Epos2Drive::~Epos2Drive() {
  master_.SubscribePdo(layout_.motion_tpdo().communication.cob_id & 0x7FF, nullptr);
  master_.SubscribePdo(layout_.status_tpdo().communication.cob_id & 0x7FF, nullptr);
}

std::string Epos2Drive::Where() const { return "EPOS2 node " + std::to_string(config_.node_id); }

// ---------------------------------------------------------------- PDOs

void Epos2Drive::OnPdo(const can::CanFrame& frame, Clock::time_point now) {
  const auto& motion = layout_.motion_tpdo().map;
  const auto& status = layout_.status_tpdo().map;
  if (frame.id == (layout_.motion_tpdo().communication.cob_id & 0x7FF)) {
    if (frame.dlc < motion.size_bytes()) {
      ++feedback_.short_pdos;
      return;
    }
    feedback_.position_counts = static_cast<std::int32_t>(motion.Read(0, frame));
    feedback_.velocity_rpm = static_cast<std::int32_t>(motion.Read(1, frame));
    feedback_.position_rad = units_.CountsToPosition(feedback_.position_counts);
    feedback_.velocity_rad_s = units_.RpmToVelocity(feedback_.velocity_rpm);
    feedback_.motion_sync = master_.syncs_sent();
    feedback_.motion_time = now;
    ++feedback_.motion_count;
  } else {
    if (frame.dlc < status.size_bytes()) {
      ++feedback_.short_pdos;
      return;
    }
    feedback_.statusword = static_cast<std::uint16_t>(status.Read(0, frame));
    feedback_.current_ma = static_cast<std::int16_t>(status.Read(1, frame));
    feedback_.state = DecodeStatusword(feedback_.statusword);
    feedback_.current_a = units_.MilliampsToCurrent(feedback_.current_ma);
    feedback_.torque_nm = units_.CurrentToTorque(feedback_.current_a);
    feedback_.status_sync = master_.syncs_sent();
    feedback_.status_time = now;
    ++feedback_.status_count;
  }
}

bool Epos2Drive::feedback_fresh() const {
  return feedback_.motion_count > 0 && feedback_.motion_sync == master_.syncs_sent();
}

bool Epos2Drive::SendRawSetpoint(std::int64_t raw) {
  if (raw < setpoint_min_ || raw > setpoint_max_) {
    ++rejected_setpoints_;
    return false;
  }
  can::CanFrame f = canopen::MakeFrame(layout_.setpoint_rpdo().communication.cob_id & 0x7FF, 0);
  layout_.setpoint_rpdo().map.Write(0, raw, &f);
  if (!master_.SendFrame(f)) {
    ++rejected_setpoints_;
    return false;
  }
  return true;
}

bool Epos2Drive::SendSetpoint(double value) {
  if (!std::isfinite(value)) {
    ++rejected_setpoints_;
    return false;
  }
  switch (config_.mode) {
    case Epos2Mode::kPosition:
    case Epos2Mode::kProfilePosition: {
      const double c = value * units_.counts_per_radian();
      if (std::abs(c) > 2.1e9) break;
      return SendRawSetpoint(units_.PositionToCounts(value));
    }
    case Epos2Mode::kVelocity: {
      const double r = value * units_.rpm_per_radian_per_second();
      if (std::abs(r) > 2.1e9) break;
      return SendRawSetpoint(units_.VelocityToRpm(value));
    }
    case Epos2Mode::kCurrent:
      return SendCurrentSetpoint(units_.TorqueToCurrent(value));
  }
  ++rejected_setpoints_;
  return false;
}

bool Epos2Drive::SendCurrentSetpoint(double current_a) {
  if (config_.mode != Epos2Mode::kCurrent || !std::isfinite(current_a) ||
      std::abs(current_a) > 32.767) {
    ++rejected_setpoints_;
    return false;
  }
  return SendRawSetpoint(units_.CurrentToMilliamps(current_a));
}

bool Epos2Drive::SendHoldSetpoint() {
  switch (config_.mode) {
    case Epos2Mode::kPosition:
    case Epos2Mode::kProfilePosition:
      if (feedback_.motion_count == 0) return false;
      return SendRawSetpoint(feedback_.position_counts);
    case Epos2Mode::kVelocity:
    case Epos2Mode::kCurrent:
      return SendRawSetpoint(0);
  }
  return false;
}

bool Epos2Drive::SendControlword(std::uint16_t cw) {
  can::CanFrame f = canopen::MakeFrame(layout_.controlword_rpdo().communication.cob_id & 0x7FF, 0);
  layout_.controlword_rpdo().map.Write(0, cw, &f);
  last_controlword_ = cw;
  cw_sync_ = master_.syncs_sent();
  // A state change (a quick stop above all) must not wait in a batching transport for the tick's
  // SYNC: hand it to the bus now.
  const bool sent = master_.SendFrame(f);
  master_.Flush();
  return sent;
}

// ---------------------------------------------------------------- 402 transitions

void Epos2Drive::StartTransition(Cia402State target, Clock::time_point now) {
  transition_.status = Epos2Transition::Status::kInProgress;
  transition_.target = target;
  transition_.failure = "";
  transition_.started = now;
  fault_reset_pending_ = false;
  cw_sync_ = master_.syncs_sent();
  // Act on the newest statusword at once (it may be stale; the next one after our command decides).
  cw_sync_ = cw_sync_ > 0 ? cw_sync_ - 1 : 0;
}

void Epos2Drive::RequestOperationEnabled(Clock::time_point now) {
  StartTransition(Cia402State::kOperationEnabled, now);
}
void Epos2Drive::RequestDisableVoltage(Clock::time_point now) {
  StartTransition(Cia402State::kSwitchOnDisabled, now);
  SendControlword(controlword::kDisableVoltage);
}
void Epos2Drive::RequestQuickStop(Clock::time_point now) {
  StartTransition(Cia402State::kQuickStopActive, now);
  profile_phase_ = ProfilePhase::kIdle;
  SendControlword(controlword::kQuickStop);
}
void Epos2Drive::RequestFaultReset(Clock::time_point now) {
  StartTransition(Cia402State::kSwitchOnDisabled, now);
  fault_reset_pending_ = true;
}

void Epos2Drive::Fail(const char* why) {
  transition_.status = Epos2Transition::Status::kFailed;
  transition_.failure = why;
}

void Epos2Drive::Update(Clock::time_point now) {
  const std::uint64_t syncs = master_.syncs_sent();
  if (syncs > checked_sync_) {
    if (feedback_.motion_sync != syncs) missed_cycles_ += syncs - checked_sync_;
    checked_sync_ = syncs;
  }
  // Profile position handshake (CiA 402 "set of set-points"): the target went out by RPDO1 and
  // is applied at the SYNC after it; then bit 4 rises, the drive acknowledges with statusword
  // bit 12, and bit 4 falls again.
  const bool fresh_status = feedback_.status_count > 0 && feedback_.status_sync > cw_sync_;
  switch (profile_phase_) {
    case ProfilePhase::kIdle:
      break;
    case ProfilePhase::kTargetSent:
      if (syncs > profile_sync_) {
        SendControlword(controlword::kEnableOperation | controlword::kNewSetPoint |
                        controlword::kChangeSetImmediately);
        profile_phase_ = ProfilePhase::kAwaitAck;
      }
      break;
    case ProfilePhase::kAwaitAck:
      if (fresh_status && (feedback_.statusword & statusword::kSetPointAcknowledge)) {
        SendControlword(controlword::kEnableOperation);
        profile_phase_ = ProfilePhase::kMoving;
      }
      break;
    case ProfilePhase::kMoving:
      if (fresh_status && !(feedback_.statusword & statusword::kSetPointAcknowledge) &&
          (feedback_.statusword & statusword::kTargetReached)) {
        profile_reached_ = true;
        profile_phase_ = ProfilePhase::kIdle;
      }
      break;
  }
  if (profile_phase_ != ProfilePhase::kIdle && feedback_.state != Cia402State::kOperationEnabled &&
      fresh_status)
    profile_phase_ = ProfilePhase::kIdle;

  if (transition_.status != Epos2Transition::Status::kInProgress) return;
  if (now - transition_.started > config_.state_transition_timeout) {
    Fail("the drive did not reach the requested state within state_transition_timeout");
    return;
  }
  if (!fresh_status) return;
  const Cia402State s = feedback_.state;
  switch (transition_.target) {
    case Cia402State::kOperationEnabled:
      switch (s) {
        case Cia402State::kOperationEnabled:
          transition_.status = Epos2Transition::Status::kSucceeded;
          break;
        case Cia402State::kFault:
        case Cia402State::kFaultReactionActive:
          Fail("the drive is in fault; reset the fault first");
          break;
        case Cia402State::kSwitchOnDisabled:
          SendControlword(controlword::kShutdown);
          break;
        case Cia402State::kReadyToSwitchOn:
          SendHoldSetpoint();
          SendControlword(controlword::kSwitchOn);
          break;
        case Cia402State::kSwitchedOn:
          SendHoldSetpoint();
          SendControlword(controlword::kEnableOperation);
          break;
        case Cia402State::kQuickStopActive:
          SendControlword(controlword::kDisableVoltage);
          break;
        case Cia402State::kNotReadyToSwitchOn:
        case Cia402State::kUnknown:
          break;  // wait: the drive switches to "switch on disabled" by itself
      }
      break;
    case Cia402State::kSwitchOnDisabled:
      if (s == Cia402State::kSwitchOnDisabled) {
        transition_.status = Epos2Transition::Status::kSucceeded;
      } else if (fault_reset_pending_ || s == Cia402State::kFault) {
        if (s == Cia402State::kFault) {
          // The rising edge of bit 7: 0 first, then 1 (both by RPDO2, applied on arrival, in
          // order).
          SendControlword(controlword::kFaultResetLow);
          SendControlword(controlword::kFaultReset);
        }
      } else if (s != Cia402State::kFaultReactionActive) {
        SendControlword(controlword::kDisableVoltage);
      }
      break;
    case Cia402State::kQuickStopActive:
      if (s == Cia402State::kQuickStopActive || s == Cia402State::kSwitchOnDisabled ||
          s == Cia402State::kFault)
        transition_.status = Epos2Transition::Status::kSucceeded;
      else if (s != Cia402State::kFaultReactionActive)
        SendControlword(controlword::kQuickStop);
      break;
    default:
      Fail("unsupported target state");
      break;
  }
}

bool Epos2Drive::StartProfileMove(double target_rad, Clock::time_point) {
  if (config_.mode != Epos2Mode::kProfilePosition ||
      feedback_.state != Cia402State::kOperationEnabled || profile_phase_ != ProfilePhase::kIdle)
    return false;
  if (!SendSetpoint(target_rad)) return false;
  profile_reached_ = false;
  profile_sync_ = master_.syncs_sent();
  profile_phase_ = ProfilePhase::kTargetSent;
  return true;
}

bool Epos2Drive::profile_target_reached() const {
  return profile_phase_ == ProfilePhase::kIdle && profile_reached_;
}

// ---------------------------------------------------------------- blocking start-up

void Epos2Drive::ForgetFeedback() {
  feedback_ = Epos2Feedback{};
  checked_sync_ = master_.syncs_sent();
  missed_cycles_ = 0;
}

void Epos2Drive::Run(Epos2Operation::Kind kind) {
  Epos2Operation op(*this, kind);
  op.Begin(Clock::now());
  // Poll as frames arrive and timers fall due (the master's and the operation's own: a SYNC
  // cycle, a timeout), stepping the operation after every poll.
  while (op.Step(Clock::now()) == Epos2Operation::Status::kInProgress)
    master_.RunUntil([&] { return op.Step(Clock::now()) != Epos2Operation::Status::kInProgress; },
                     op.wake_at());
  if (op.status() == Epos2Operation::Status::kFailed)
    throw Epos2Error(op.error(), op.sdo_abort_code());
}

void Epos2Drive::Configure() {
  Run(Epos2Operation::Kind::kBootWait);
  Run(Epos2Operation::Kind::kConfiguration);
  Run(Epos2Operation::Kind::kPdoMapping);
}

void Epos2Drive::StartOperational() { Run(Epos2Operation::Kind::kOperational); }

void Epos2Drive::Enable() { Run(Epos2Operation::Kind::kEnable); }

void Epos2Drive::Disable() { Run(Epos2Operation::Kind::kDisable); }

void Epos2Drive::ResetFault() { Run(Epos2Operation::Kind::kFaultReset); }

void Epos2Drive::Stop() {
  Disable();
  master_.SendNmt(NmtCommand::kEnterPreOperational, config_.node_id);
}

}  // namespace forcesync::hardware::epos2
