#include "emulation/devices/emulated_cia402.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hardware/canopen/data_type.h"
#include "hardware/epos2/epos2_config.h"
#include "hardware/epos2/epos2_error_codes.h"
#include "hardware/epos2/epos2_objects.h"

namespace forcesync::emulation::devices {

using canopen::DataType;
using epos2::Cia402Command;
using epos2::Cia402CommandName;
using epos2::Cia402State;
using epos2::Cia402StateName;
using epos2::DecodeControlword;
using epos2::Epos2ErrorCodeText;
using epos2::Epos2Mode;
using epos2::Epos2ModeName;
using epos2::Epos2StatuswordOf;
namespace controlword = epos2::controlword;
namespace statusword = epos2::statusword;
namespace object = epos2::object;
namespace epos2_error = epos2::epos2_error;

namespace {
// Physics sub-step: the EPOS2's 1 kHz position/velocity loop.
constexpr double kStepSeconds = 0.001;

std::int64_t Clamp(std::int64_t v, DataType t) {
  return std::clamp(v, canopen::DataTypeMin(t), canopen::DataTypeMax(t));
}
}  // namespace

EmulatedCia402::EmulatedCia402(EmulatedNodeLink& link, canopen::ObjectDictionary& od,
                               const epos2::Epos2UnitConfig& units, DrivePhysics& physics,
                               EmulatedEmcy& emcy)
    : link_(link), od_(od), unit_config_(units), units_(units), physics_(physics), emcy_(emcy) {}

void EmulatedCia402::PowerOn(Clock::time_point now) {
  last_advance_ = now;
  // Initialisation ends in "switch on disabled" (CiA 402 transitions 0 and 1); a reset of the
  // communication alone leaves the drive's state as it was.
  if (state_ == Cia402State::kNotReadyToSwitchOn)
    SetState(Cia402State::kSwitchOnDisabled, now, "power on");
  UpdateActuals();
}

void EmulatedCia402::ResetApplication() {
  controlword_ = 0;
  state_ = Cia402State::kNotReadyToSwitchOn;
  profile_moving_ = false;
}

void EmulatedCia402::OnModeWritten(std::int64_t mode, Clock::time_point now) {
  od_.Set(object::kModesOfOperationDisplay, mode);
  profile_moving_ = false;
  profile_position_ = physics_.Measure().position_rad;
  link_.Record(now, "mode", object::kModesOfOperation, mode, 0,
               std::string(Epos2ModeName(static_cast<Epos2Mode>(mode))));
  UpdateDemand();
}

Epos2Mode EmulatedCia402::display_mode() const {
  return static_cast<Epos2Mode>(od_.Get(object::kModesOfOperationDisplay));
}

std::int8_t EmulatedCia402::mode() const {
  return static_cast<std::int8_t>(od_.Get(object::kModesOfOperationDisplay));
}

EmulatedCia402::Clock::time_point EmulatedCia402::next_step() const {
  return demand_.kind != DriveDemand::Kind::kPowerOff ? last_advance_ + std::chrono::milliseconds(1)
                                                      : Clock::time_point::max();
}

std::uint16_t EmulatedCia402::statusword() const {
  std::uint16_t sw = Epos2StatuswordOf(state_);
  const auto mode = display_mode();
  if (state_ == Cia402State::kOperationEnabled && mode == Epos2Mode::kProfilePosition &&
      !profile_moving_)
    sw |= statusword::kTargetReached;
  if (setpoint_acknowledged_) sw |= statusword::kSetPointAcknowledge;
  return sw;
}

void EmulatedCia402::UpdateDemand() {
  const auto mode = display_mode();
  switch (state_) {
    case Cia402State::kOperationEnabled:
      switch (mode) {
        case Epos2Mode::kPosition:
          demand_ = {DriveDemand::Kind::kPosition,
                     units_.CountsToPosition(od_.Get(object::kPositionModeSetting))};
          break;
        case Epos2Mode::kVelocity:
          demand_ = {DriveDemand::Kind::kVelocity,
                     units_.RpmToVelocity(od_.Get(object::kVelocityModeSetting))};
          break;
        case Epos2Mode::kCurrent: {
          const std::int64_t limit = od_.Get(object::kOutputCurrentLimit);
          demand_ = {DriveDemand::Kind::kCurrent,
                     units_.MilliampsToCurrent(
                         std::clamp(od_.Get(object::kCurrentModeSetting), -limit, limit))};
          break;
        }
        case Epos2Mode::kProfilePosition:
          demand_ = {DriveDemand::Kind::kPosition, profile_position_};
          break;
      }
      break;
    case Cia402State::kQuickStopActive:
    case Cia402State::kFaultReactionActive:
      demand_ = {DriveDemand::Kind::kVelocity, ramp_velocity_};
      break;
    default:
      demand_ = {DriveDemand::Kind::kPowerOff, 0};
  }
}

void EmulatedCia402::SetState(Cia402State s, Clock::time_point now, const char* why) {
  if (s == state_) return;
  const DriveMeasurement m = physics_.Measure();
  if (s == Cia402State::kQuickStopActive || s == Cia402State::kFaultReactionActive)
    ramp_velocity_ = m.velocity_rad_s;
  if (s == Cia402State::kOperationEnabled) {
    profile_position_ = m.position_rad;
    profile_velocity_ = 0;
    profile_moving_ = false;
  }
  if (s != Cia402State::kOperationEnabled) setpoint_acknowledged_ = false;
  state_ = s;
  od_.Set(object::kStatusword, statusword());
  link_.Record(now, "402-state", object::kStatusword, static_cast<std::int64_t>(s), 0,
               std::string(Cia402StateName(s)) + " (" + why + ")");
  UpdateDemand();
}

void EmulatedCia402::EnterFault(std::uint16_t code, Clock::time_point now, const std::string& why) {
  ++faults_;
  link_.Record(
      now, "fault", {}, 0, code,
      std::string(Epos2ErrorCodeText(code).empty() ? "device error" : Epos2ErrorCodeText(code)) +
          ": " + why);
  emcy_.Raise(code, now);
  if (state_ == Cia402State::kOperationEnabled || state_ == Cia402State::kQuickStopActive)
    SetState(Cia402State::kFaultReactionActive, now,
             "fault reaction: braking on the quick stop ramp");
  else if (state_ != Cia402State::kFaultReactionActive)
    SetState(Cia402State::kFault, now, "fault");
}

void EmulatedCia402::OnControlword(std::uint16_t cw, Clock::time_point now) {
  const bool bit7_rising = (cw & 0x80) && !(controlword_ & 0x80);
  const bool bit4_rising =
      (cw & controlword::kNewSetPoint) && !(controlword_ & controlword::kNewSetPoint);
  const bool bit4_falling =
      !(cw & controlword::kNewSetPoint) && (controlword_ & controlword::kNewSetPoint);
  controlword_ = cw;
  if (state_ == Cia402State::kFault) {
    if (bit7_rising) {
      if (on_fault_reset_) on_fault_reset_();
      link_.Record(now, "fault-reset", object::kControlword, cw, emcy_.last_error_code(),
                   "rising edge of controlword bit 7");
      emcy_.Reset(now);
      SetState(Cia402State::kSwitchOnDisabled, now, "fault reset");
    }
    return;
  }
  if (state_ == Cia402State::kFaultReactionActive || state_ == Cia402State::kNotReadyToSwitchOn)
    return;
  const Cia402Command c = DecodeControlword(cw & 0x7F);
  const Cia402State s = state_;
  auto go = [&](Cia402State to) { SetState(to, now, std::string(Cia402CommandName(c)).c_str()); };
  switch (s) {
    case Cia402State::kSwitchOnDisabled:
      if (c == Cia402Command::kShutdown) go(Cia402State::kReadyToSwitchOn);
      break;
    case Cia402State::kReadyToSwitchOn:
      if (c == Cia402Command::kSwitchOn)
        go(Cia402State::kSwitchedOn);
      else if (c == Cia402Command::kEnableOperation)
        go(Cia402State::kOperationEnabled);
      else if (c == Cia402Command::kDisableVoltage || c == Cia402Command::kQuickStop)
        go(Cia402State::kSwitchOnDisabled);
      break;
    case Cia402State::kSwitchedOn:
      if (c == Cia402Command::kEnableOperation)
        go(Cia402State::kOperationEnabled);
      else if (c == Cia402Command::kShutdown)
        go(Cia402State::kReadyToSwitchOn);
      else if (c == Cia402Command::kDisableVoltage || c == Cia402Command::kQuickStop)
        go(Cia402State::kSwitchOnDisabled);
      break;
    case Cia402State::kOperationEnabled:
      if (c == Cia402Command::kSwitchOn)
        go(Cia402State::kSwitchedOn);  // disable operation
      else if (c == Cia402Command::kShutdown)
        go(Cia402State::kReadyToSwitchOn);
      else if (c == Cia402Command::kDisableVoltage)
        go(Cia402State::kSwitchOnDisabled);
      else if (c == Cia402Command::kQuickStop)
        go(Cia402State::kQuickStopActive);
      break;
    case Cia402State::kQuickStopActive:
      if (c == Cia402Command::kDisableVoltage) go(Cia402State::kSwitchOnDisabled);
      break;
    default:
      break;
  }
  if (state_ == Cia402State::kOperationEnabled && display_mode() == Epos2Mode::kProfilePosition) {
    if (bit4_rising) {
      profile_target_ = units_.CountsToPosition(od_.Get(object::kTargetPosition));
      profile_moving_ = true;
      setpoint_acknowledged_ = true;
      link_.Record(now, "profile-target", object::kTargetPosition, od_.Get(object::kTargetPosition),
                   0, "new set-point accepted");
    } else if (bit4_falling) {
      setpoint_acknowledged_ = false;
    }
  }
  od_.Set(object::kStatusword, statusword());
}

// One step of the profile position mode's trapezoidal profile towards the target: accelerate at
// 0x6083 up to 0x6081, brake at 0x6084 when the braking distance reaches the target.
void EmulatedCia402::StepProfile(double h) {
  const double sign = unit_config_.invert_direction ? -1 : 1;
  const double vmax = std::abs(units_.RpmToVelocity(od_.Get(object::kProfileVelocity)) * sign);
  const double acc = std::abs(units_.RpmToVelocity(od_.Get(object::kProfileAcceleration)));
  const double dec = std::abs(units_.RpmToVelocity(od_.Get(object::kProfileDeceleration)));
  const double to_go = profile_target_ - profile_position_;
  const double dir = to_go >= 0 ? 1.0 : -1.0;
  const double v = profile_velocity_;
  const double braking = v * v / (2 * dec);
  double nv;
  if (std::abs(to_go) <= braking + std::abs(v) * h && v * dir > 0)
    nv = v - std::copysign(std::min(std::abs(v), dec * h), v);
  else
    nv = std::clamp(v + dir * acc * h, -vmax, vmax);
  profile_position_ += 0.5 * (v + nv) * h;
  profile_velocity_ = nv;
  if (std::abs(profile_target_ - profile_position_) < 0.5 / units_.counts_per_radian() ||
      (nv == 0 && std::abs(profile_target_ - profile_position_) < dec * h * h)) {
    profile_position_ = profile_target_;
    profile_velocity_ = 0;
    profile_moving_ = false;
  }
  demand_ = {DriveDemand::Kind::kPosition, profile_position_};
}

void EmulatedCia402::Advance(Clock::time_point now) {
  double remaining = std::chrono::duration<double>(now - last_advance_).count();
  if (remaining <= 0) return;
  last_advance_ = now;
  const double qs_decel = units_.RpmToVelocity(od_.Get(object::kQuickStopDeceleration)) *
                          (unit_config_.invert_direction ? -1 : 1);
  while (remaining > 1e-12) {
    const double h = std::min(remaining, kStepSeconds);
    remaining -= h;
    if (state_ == Cia402State::kQuickStopActive || state_ == Cia402State::kFaultReactionActive) {
      const double dv = std::abs(qs_decel) * h;
      ramp_velocity_ =
          std::abs(ramp_velocity_) <= dv ? 0 : ramp_velocity_ - std::copysign(dv, ramp_velocity_);
      demand_ = {DriveDemand::Kind::kVelocity, ramp_velocity_};
      if (ramp_velocity_ == 0) {
        physics_.Step(demand_, h);
        if (state_ == Cia402State::kQuickStopActive)
          SetState(Cia402State::kSwitchOnDisabled, now, "quick stop completed");
        else
          SetState(Cia402State::kFault, now, "fault reaction completed");
        continue;
      }
    } else if (state_ == Cia402State::kOperationEnabled && profile_moving_ &&
               display_mode() == Epos2Mode::kProfilePosition) {
      StepProfile(h);
    }
    physics_.Step(demand_, h);
    const DriveMeasurement m = physics_.Measure();
    const double av = 1 - std::exp(-2 * 3.14159265358979 * 5.0 * h);   // 0x2028: 5 Hz low-pass
    const double ai = 1 - std::exp(-2 * 3.14159265358979 * 50.0 * h);  // 0x2027: 50 Hz low-pass
    averaged_velocity_ += av * (m.velocity_rad_s - averaged_velocity_);
    averaged_current_ += ai * (m.current_a - averaged_current_);
    if (state_ == Cia402State::kOperationEnabled && demand_.kind == DriveDemand::Kind::kPosition) {
      const std::int64_t err = std::llabs(units_.PositionToCounts(demand_.value) -
                                          units_.PositionToCounts(m.position_rad));
      if (err > od_.Get(object::kMaxFollowingError)) {
        char why[96];
        std::snprintf(why, sizeof why, "following error %lld qc exceeds 0x6065 = %lld qc",
                      static_cast<long long>(err),
                      static_cast<long long>(od_.Get(object::kMaxFollowingError)));
        EnterFault(epos2_error::kFollowingError, now, why);
      }
    }
  }
  UpdateActuals();
}

void EmulatedCia402::UpdateActuals() {
  const DriveMeasurement m = physics_.Measure();
  od_.Set(object::kPositionActual,
          Clamp(units_.PositionToCounts(m.position_rad), DataType::kInteger32));
  od_.Set(object::kVelocityActual,
          Clamp(units_.VelocityToRpm(m.velocity_rad_s), DataType::kInteger32));
  od_.Set(object::kCurrentActual,
          Clamp(units_.CurrentToMilliamps(m.current_a), DataType::kInteger16));
  od_.Set(object::kVelocityActualAveraged,
          Clamp(units_.VelocityToRpm(averaged_velocity_), DataType::kInteger32));
  od_.Set(object::kCurrentActualAveraged,
          Clamp(units_.CurrentToMilliamps(averaged_current_), DataType::kInteger16));
  if (demand_.kind == DriveDemand::Kind::kPosition)
    od_.Set(object::kPositionDemand,
            Clamp(units_.PositionToCounts(demand_.value), DataType::kInteger32));
  if (demand_.kind == DriveDemand::Kind::kVelocity)
    od_.Set(object::kVelocityDemand,
            Clamp(units_.VelocityToRpm(demand_.value), DataType::kInteger32));
  od_.Set(object::kStatusword, statusword());
}

}  // namespace forcesync::emulation::devices
