#include "hardware/rig/joint_rig.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "hardware/epos2/epos2_error_codes.h"
#include "hardware/epos2/epos2_objects.h"
#include "hardware/netft/netft_error.h"
#include "hardware/netft/netft_status.h"
#include "hardware/realtime/real_time_privileges.h"
#include "hardware/world/hardware_joint_world.h"

namespace forcesync::hardware::rig {

using realtime::TickResult;
using realtime::TickTiming;
using world::CommandDecision;

namespace {

const JointRigConfig& Checked(const JointRigConfig& c) {
  const std::vector<std::string> problems = c.Problems();
  if (!problems.empty()) {
    std::string text = "the rig configuration is incomplete or wrong:";
    for (const std::string& p : problems) text += "\n  " + p;
    throw std::invalid_argument(text);
  }
  return c;
}

epos2::Epos2Config EffectiveDrive(const JointRigConfig& c) {
  epos2::Epos2Config d = c.drive;
  if (std::isnan(d.profile_velocity_rad_s)) d.profile_velocity_rad_s = d.max_velocity_rad_s / 2;
  d.startup_sync_period = std::chrono::duration_cast<std::chrono::microseconds>(
      std::chrono::duration<double>(c.period_s));
  return d;
}

std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  return buffer;
}

const char* Text(std::string_view v) { return v.empty() ? "" : v.data(); }

safety::SensorCondition ConditionOf(std::uint32_t status) {
  if (status & netft::status_bit::kSaturationOrAdError) return safety::SensorCondition::kSaturated;
  switch (netft::ClassifyNetFtStatus(status)) {
    case netft::NetFtStatusSeverity::kOk:
      return safety::SensorCondition::kOk;
    case netft::NetFtStatusSeverity::kMonitorCondition:
      return safety::SensorCondition::kMonitorCondition;
    case netft::NetFtStatusSeverity::kError:
      break;
  }
  return safety::SensorCondition::kError;
}

const char* PhaseName(int phase) {
  static const char* const names[] = {"idle", "approach", "tare", "control", "stop ramp"};
  return names[phase];
}

// Minimum-jerk blend 0 → 1 over s ∈ [0, 1].
double MinimumJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

}  // namespace

const char* RigRunOutcomeName(RigRunOutcome outcome) {
  switch (outcome) {
    case RigRunOutcome::kCompleted:
      return "completed";
    case RigRunOutcome::kOperatorStop:
      return "operator_stop";
    case RigRunOutcome::kFault:
      return "fault";
    case RigRunOutcome::kPreflightFailed:
      return "preflight_failed";
    case RigRunOutcome::kError:
      return "error";
  }
  return "?";
}

bool PreflightReport::ok() const {
  if (items.empty()) return false;
  for (const PreflightItem& i : items)
    if (!i.ok) return false;
  return true;
}

std::string PreflightReport::FirstFailure() const {
  for (const PreflightItem& i : items)
    if (!i.ok) return i.name + ": " + i.detail;
  return items.empty() ? "the pre-flight check did not run" : "";
}

JointRig::JointRig(const JointRigConfig& config)
    : config_(Checked(config)),
      supervisor_(config.limits, config.SetpointKind(), config.period_s) {}

JointRig::~JointRig() { Close(); }

void JointRig::Open() {
  if (is_open()) return;
  Open(can::OpenCanTransport(config_.can_uri));
}

void JointRig::Open(std::unique_ptr<can::CanTransport> transport) {
  if (is_open()) throw std::logic_error("JointRig::Open(): already open");
  canopen::CanOpenMasterConfig m;
  m.node_id = config_.master_node_id;
  m.heartbeat_period = config_.master_heartbeat_period;
  m.sdo_timeout = config_.sdo_timeout;
  // Made in order and kept only when all succeeded, so that a failure leaves the rig closed.
  auto master = std::make_unique<canopen::CanOpenMaster>(*transport, m);
  auto drive = std::make_unique<epos2::Epos2Drive>(*master, EffectiveDrive(config_));
  auto client = std::make_unique<netft::NetFtClient>(config_.SensorOptions());
  auto sensor = std::make_unique<world::JointTorqueSensor>(*client, config_.mapping);
  transport_ = std::move(transport);
  master_ = std::move(master);
  drive_ = std::move(drive);
  client_ = std::move(client);
  sensor_ = std::move(sensor);
}

std::unique_ptr<systems::Diagram> JointRig::BuildWorld() {
  if (!is_open()) throw std::logic_error("JointRig::BuildWorld() before Open()");
  return world::BuildHardwareJointWorld(*drive_, *sensor_, *this, config_.period_s);
}

double JointRig::HoldSetpoint() const {
  return config_.SetpointKind() == safety::SetpointKind::kPosition ? drive_->feedback().position_rad
                                                                   : 0.0;
}

// ------------------------------------------------------------------------------ pre-flight

bool JointRig::CheckPreflight(PreflightReport* report, double start, bool reset_fault) {
  auto add = [&](std::string name, bool ok, std::string detail) {
    report->items.push_back({std::move(name), ok, std::move(detail)});
    return ok;
  };
  const safety::SafetyLimits& l = config_.limits;
  if (!add("limits set", true,
           Format("angle [%.4f, %.4f] rad, |velocity| %.3g rad/s, braking %.3g rad/s^2, |current| "
                  "%.3g A, |torque| %.3g N m (= %.3g N x %.3g m unless set), |force| %.3g N, "
                  "setpoint rate %.3g %s, sensor age %.3g s, %d consecutive deadline misses",
                  l.angle_min_rad, l.angle_max_rad, l.velocity_rad_s, l.braking_deceleration_rad_s2,
                  l.current_a, l.EffectiveExternalTorque(), l.contact_force_n,
                  l.contact_lever_arm_m, l.contact_force_n, l.setpoint_rate,
                  safety::SetpointRateUnit(config_.SetpointKind()), l.sensor_age_s,
                  l.deadline_misses)))
    return false;

  const std::uint8_t node = config_.drive.node_id;
  // A drive left in fault keeps its 402 state through the NMT reset communication that starts
  // the configuration, but not its error history: 0x1003 is in the communication profile area,
  // which that reset returns to its power-on values (CiA 301). So the last error is read first,
  // while it is still there (by SDO, which works in pre-operational and operational; a drive that
  // does not answer is left to the configuration's own, clearer, error).
  std::uint16_t error_before_reset = 0;
  try {
    const auto sw =
        static_cast<std::uint16_t>(master_->ReadSdo(node, epos2::object::kStatusword, false));
    const epos2::Cia402State state = epos2::DecodeStatusword(sw);
    if (state == epos2::Cia402State::kFault || state == epos2::Cia402State::kFaultReactionActive)
      error_before_reset = static_cast<std::uint16_t>(
          master_->ReadSdo(node, canopen::ObjectAddress{0x1003, 1}, false) & 0xFFFF);
  } catch (const std::exception&) {
  }
  try {
    drive_->Configure();
  } catch (const std::exception& e) {
    return add("drive found and configured", false, e.what());
  }
  std::string name;
  try {
    name = master_->ReadSdoString(node, epos2::object::kDeviceName);
  } catch (const std::exception&) {
    name = "(device name not readable)";
  }
  add("drive found and configured", true,
      Format("node %u \"%s\" on %s: identity checked, %s, every start-up object written and read "
             "back, PDOs mapped",
             node, name.c_str(), config_.can_uri.c_str(),
             std::string(epos2::Epos2ModeName(config_.drive.mode)).c_str()));

  try {
    drive_->StartOperational();
  } catch (const std::exception& e) {
    return add("drive operational", false, e.what());
  }
  add("drive operational", true, "NMT operational, heartbeat received");

  // The drive's 402 state, read by SDO (nothing moves).
  try {
    const auto sw =
        static_cast<std::uint16_t>(master_->ReadSdo(node, epos2::object::kStatusword, false));
    epos2::Cia402State state = epos2::DecodeStatusword(sw);
    if (state == epos2::Cia402State::kFault || state == epos2::Cia402State::kFaultReactionActive) {
      std::uint16_t code = error_before_reset;
      bool known = code != 0;
      if (!known) {
        try {
          code = static_cast<std::uint16_t>(
              master_->ReadSdo(node, canopen::ObjectAddress{0x1003, 1}, false) & 0xFFFF);
          known = true;
        } catch (const std::exception&) {
        }
      }
      const std::string last =
          known ? Format("0x%04X %s", code, Text(epos2::Epos2ErrorCodeText(code))) : "unknown";
      if (!reset_fault)
        return add("drive not in fault", false,
                   "the drive is in fault (last error " + last +
                       "): find and remove the cause, then run again with --reset-fault (a "
                       "restart after a fault is an explicit act)");
      drive_->ResetFault();
      add("drive not in fault", true,
          "the drive was in fault (last error " + last + "); reset as asked (--reset-fault)");
    } else {
      add("drive not in fault", true,
          Format("state \"%s\" (statusword 0x%04X)", Text(epos2::Cia402StateName(state)), sw));
    }
  } catch (const std::exception& e) {
    return add("drive not in fault", false, e.what());
  }

  // The sensor streams, with a healthy status.
  try {
    const Clock::time_point begin = Clock::now();
    const auto timeout = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(config_.netft_start_timeout_s));
    client_->StartStreaming();
    sensor_->MarkStreamingStart(begin);
    Clock::time_point next_request = begin + std::chrono::milliseconds(50);
    while (!client_->has_sample() && Clock::now() - begin < timeout) {
      master_->RunUntil(std::min(next_request, begin + timeout));  // keeps the heartbeat going
      client_->Poll(std::chrono::microseconds(0));
      if (!client_->has_sample() && Clock::now() >= next_request) {
        client_->StartStreaming();  // a start request is one datagram and may be lost
        next_request += std::chrono::milliseconds(50);
      }
    }
    if (!client_->has_sample())
      return add("sensor streaming", false,
                 Format("no record from the Net F/T at %s within %.3g s of the streaming request "
                        "(%llu socket errors: is the box on, at this address, on this network?)",
                        client_->endpoint().c_str(), config_.netft_start_timeout_s,
                        static_cast<unsigned long long>(client_->stats().socket_errors)));
    // Let a few records come to judge the status on a settled stream.
    master_->RunUntil(Clock::now() + std::chrono::milliseconds(20));
    sensor_->Update(Clock::now());
    const std::uint32_t status = sensor_->reading().status;
    if (ConditionOf(status) != safety::SensorCondition::kOk)
      return add("sensor streaming", false,
                 "the Net F/T reports status 0x" + Format("%08X", status) + ": " +
                     netft::DescribeNetFtStatus(status));
    add("sensor streaming", true,
        Format("records from %s, status healthy, |F| = %.3f N, tau = %.4f N m (untared)",
               client_->endpoint().c_str(), sensor_->reading().force_n,
               sensor_->reading().torque_nm));
  } catch (const std::exception& e) {
    return add("sensor streaming", false, e.what());
  }

  // The joint inside its limits, and its distance to the controller's start.
  double angle = 0;
  try {
    angle = drive_->units().CountsToPosition(
        master_->ReadSdo(node, epos2::object::kPositionActual, true));
  } catch (const std::exception& e) {
    return add("joint inside its limits", false, e.what());
  }
  if (angle < l.angle_min_rad || angle > l.angle_max_rad)
    return add("joint inside its limits", false,
               Format("the joint is at %.4f rad, outside [%.4f, %.4f] rad: move it inside by hand "
                      "(drive disabled) before the run",
                      angle, l.angle_min_rad, l.angle_max_rad));
  add("joint inside its limits", true,
      Format("at %.4f rad, inside [%.4f, %.4f] rad", angle, l.angle_min_rad, l.angle_max_rad));

  if (start < l.angle_min_rad || start > l.angle_max_rad)
    return add("start angle reachable", false,
               Format("the controller starts at %.4f rad, outside the angle limits [%.4f, %.4f] "
                      "rad",
                      start, l.angle_min_rad, l.angle_max_rad));
  if (config_.SetpointKind() == safety::SetpointKind::kPosition) {
    add("start angle reachable", true,
        Format("the joint will move %.4f rad to the controller's start angle %.4f rad at <= %.3g "
               "rad/s",
               start - angle, start, config_.approach_speed_rad_s));
  } else if (std::abs(angle - start) > config_.start_tolerance_rad) {
    return add("start angle reachable", false,
               Format("the joint is at %.4f rad, %.4f rad from the controller's start angle %.4f "
                      "rad, more than start.tolerance = %.4f rad: in %s mode the rig does not "
                      "move it there; move it by hand (drive disabled)",
                      angle, angle - start, start, config_.start_tolerance_rad,
                      safety::SetpointKindName(config_.SetpointKind())));
  } else {
    add("start angle reachable", true,
        Format("the joint is %.4f rad from the controller's start angle", angle - start));
  }
  return true;
}

PreflightReport JointRig::Preflight(double start_angle_rad, bool reset_fault) {
  PreflightReport report;
  if (!is_open()) {
    report.items.push_back({"rig open", false, "JointRig::Open() was not called"});
    return report;
  }
  preflight_passed_ = CheckPreflight(&report, start_angle_rad, reset_fault);
  return report;
}

// ------------------------------------------------------------------------------ the tick

void JointRig::DrainMasterEvents(double time_s) {
  canopen::MasterEvent e;
  while (master_->PopEvent(&e)) {
    if (e.node != config_.drive.node_id) continue;
    std::uint16_t code = 0;
    switch (e.kind) {
      case canopen::MasterEventKind::kEmcy:
        code = e.emcy.error_code;
        if (code == 0) continue;  // "error reset or no error"
        ++emcy_count_;
        last_emcy_code_ = code;
        break;
      case canopen::MasterEventKind::kHeartbeatLost:
        ++heartbeat_losses_;
        break;
      case canopen::MasterEventKind::kBootUp:
        boot_up_seen_ = true;
        break;
      case canopen::MasterEventKind::kNmtStateChanged:
      case canopen::MasterEventKind::kHeartbeatResumed:
        break;
    }
    if (seen_count_ < seen_.size()) seen_[seen_count_++] = {time_s, e.kind, code};
  }
}

safety::SafetySample JointRig::Sample(double time_s, double setpoint, Clock::time_point now) const {
  safety::SafetySample s;
  s.tick = tick_;
  s.time_s = time_s;
  s.setpoint = setpoint;
  const epos2::Epos2Feedback& f = drive_->feedback();
  s.angle_rad = f.position_rad;
  s.velocity_rad_s = f.velocity_rad_s;
  s.current_a = f.current_a;
  const world::JointTorqueReading& r = sensor_->reading();
  s.external_torque_nm = r.torque_nm;
  s.contact_force_n = r.force_n;
  s.sensor_age_s = r.age_s;
  s.sensor_status = r.status;
  s.sensor_condition = ConditionOf(r.status);
  s.drive_feedback_age_s =
      f.motion_count > 0 ? std::max(0.0, std::chrono::duration<double>(now - f.motion_time).count())
                         : 0.0;
  s.drive_operation_enabled = f.state == epos2::Cia402State::kOperationEnabled && !boot_up_seen_;
  s.drive_state =
      boot_up_seen_ ? "boot-up (the drive restarted)" : Text(epos2::Cia402StateName(f.state));
  s.drive_heartbeat_lost = master_->node_status(config_.drive.node_id).heartbeat_lost;
  s.drive_emcy_count = emcy_count_;
  s.drive_emcy_code = last_emcy_code_;
  s.drive_emcy_text = Text(epos2::Epos2ErrorCodeText(last_emcy_code_));
  s.consecutive_deadline_misses = consecutive_misses_;
  return s;
}

void JointRig::QuickStop(double time_s) {
  if (quick_stop_sent_) return;
  drive_->RequestQuickStop(Clock::now());  // RPDO2, flushed at once
  quick_stop_sent_ = true;
  quick_stop_tick_ = tick_;
  quick_stop_time_s_ = time_s;
}

CommandDecision JointRig::Review(double time_s, double setpoint) {
  if (supervisor_.tripped()) return {CommandDecision::Action::kNone, 0.0};
  if (supervisor_.Check(Sample(time_s, setpoint, Clock::now())))
    return {CommandDecision::Action::kSend, setpoint};
  return {CommandDecision::Action::kQuickStop, 0.0};
}

void JointRig::Sent(const CommandDecision& decision, bool accepted) {
  switch (decision.action) {
    case CommandDecision::Action::kSend:
      if (accepted) {
        last_sent_setpoint_ = decision.value;
      } else {
        command_refused_ = true;
        supervisor_.Trip(safety::SafetyFaultCause::kRunError, tick_, tick_time_s_,
                         "the drive class or the bus refused the command (a value its object "
                         "cannot hold, or a full transmit queue)",
                         decision.value);
        QuickStop(tick_time_s_);
      }
      break;
    case CommandDecision::Action::kQuickStop:
      if (!quick_stop_sent_) {
        // The block sent it; record where.
        quick_stop_sent_ = true;
        quick_stop_tick_ = tick_;
        quick_stop_time_s_ = tick_time_s_;
      }
      break;
    case CommandDecision::Action::kNone:
      break;
  }
}

void JointRig::BeginCycle(const TickTiming& timing, Clock::time_point now) {
  sync_missed_ = false;
  if (config_.pacing == RigPacing::kSync) {
    master_->SendSync();
    const Clock::time_point until =
        timing.deadline + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(config_.sync_timeout_s));
    const bool fresh = master_->RunUntil([&] { return drive_->feedback_fresh(); }, until);
    if (!fresh) {
      sync_missed_ = true;
      ++sync_timeouts_;
    }
    now = Clock::now();
  } else {
    master_->Poll(now);
  }
  drive_->Update(now);
  DrainMasterEvents(tick_time_s_);
  sensor_->Update(now);
  // The deadline-miss limit is the control loop's: there the controller's discrete time is
  // real time, and a late tick is a late command. The approach, the tare and the stop ramp
  // follow the rig's own precomputed setpoints (the drive holds the last one through a late
  // tick) and are watched by every other check; their misses are counted (sync_timeouts), not
  // held against the limit.
  consecutive_misses_ =
      phase_ != Phase::kControl
          ? 0
          : timing.consecutive_misses + (sync_missed_ && !timing.deadline_missed ? 1 : 0);
  const double age = sensor_->reading().age_s;
  if (age > max_sensor_age_s_) max_sensor_age_s_ = age;
  const auto& f = drive_->feedback();
  if (f.motion_count > 0) {
    const double fa = std::chrono::duration<double>(now - f.motion_time).count();
    if (fa > max_feedback_age_s_) max_feedback_age_s_ = fa;
  }
}

void JointRig::EndCycle() {
  if (config_.pacing == RigPacing::kClock)
    master_->SendSync();
  else
    master_->Flush();
}

void JointRig::SendPhaseSetpoint(double time_s, double setpoint) {
  const CommandDecision d = Review(time_s, setpoint);
  bool accepted = true;
  if (d.action == CommandDecision::Action::kSend)
    accepted = config_.drive.mode == epos2::Epos2Mode::kCurrent
                   ? drive_->SendCurrentSetpoint(d.value)
                   : drive_->SendSetpoint(d.value);
  else if (d.action == CommandDecision::Action::kQuickStop)
    QuickStop(time_s);
  Sent(d, accepted);
}

TickResult JointRig::Tick(const TickTiming& timing) {
  TickResult result;
  tick_ = timing.tick;
  const double T = config_.period_s;
  tick_time_s_ = static_cast<double>(timing.tick) * T;
  BeginCycle(timing, timing.woke);
  if (stop_ != nullptr && stop_->requested()) stop_requested_ = true;

  switch (phase_) {
    case Phase::kControl: {
      try {
        const systems::EventStatus status = executor_->Tick(tick_time_s_);
        if (!status.ok) {
          supervisor_.Trip(safety::SafetyFaultCause::kNonFinite, tick_, tick_time_s_,
                           status.message.c_str());
          QuickStop(tick_time_s_);
        }
      } catch (const std::exception& e) {
        supervisor_.Trip(safety::SafetyFaultCause::kRunError, tick_, tick_time_s_, e.what());
        QuickStop(tick_time_s_);
      }
      if (observer_ != nullptr) observer_->OnTick(*context_);
      // The last tick is k = phase_ticks_ − 1 (t = duration); a stop request ends it at this one.
      result.finished = supervisor_.tripped() || stop_requested_ || tick_ + 1 >= phase_ticks_;
      break;
    }
    case Phase::kApproach:
    case Phase::kRamp: {
      const double s = phase_duration_s_ > 0 ? tick_time_s_ / phase_duration_s_ : 1.0;
      const double blend = phase_ == Phase::kApproach ? MinimumJerk(s) : std::clamp(s, 0.0, 1.0);
      SendPhaseSetpoint(tick_time_s_,
                        phase_start_value_ + (phase_end_value_ - phase_start_value_) * blend);
      result.finished = supervisor_.tripped() || tick_ + 1 >= phase_ticks_ ||
                        (phase_ == Phase::kApproach && stop_requested_);
      break;
    }
    case Phase::kTare: {
      if (tare_powered_) SendPhaseSetpoint(tick_time_s_, phase_end_value_);
      const world::JointTorqueReading& r = sensor_->reading();
      if (r.has_sample && r.rdt_sequence != tare_last_sequence_) {
        tare_.Add(sensor_->raw());
        tare_last_sequence_ = r.rdt_sequence;
      }
      tare_max_velocity_ =
          std::max(tare_max_velocity_, std::abs(drive_->feedback().velocity_rad_s));
      result.finished = supervisor_.tripped() || stop_requested_ || tick_ + 1 >= phase_ticks_;
      break;
    }
    case Phase::kIdle:
      result.finished = true;
      break;
  }
  EndCycle();
  if (supervisor_.tripped() && fault_phase_[0] == '\0')
    fault_phase_ = PhaseName(static_cast<int>(phase_));
  result.command_sent = Clock::now();
  result.deadline_missed = sync_missed_;
  return result;
}

void JointRig::RunPhase(Phase phase, long ticks, realtime::TickLatencyRecord* record) {
  phase_ = phase;
  phase_ticks_ = std::max(1L, ticks);
  realtime::RealTimeRunner runner({std::chrono::duration_cast<std::chrono::nanoseconds>(
                                      std::chrono::duration<double>(config_.period_s))},
                                  record);
  const Clock::time_point start = Clock::now() + std::chrono::microseconds(200);
  if (phase == Phase::kControl) control_start_ = start;
  runner.Run(*this, start);
  phase_ = Phase::kIdle;
}

// ------------------------------------------------------------------------------ the run

void JointRig::AddEvent(RigRunReport* report, double time_s, std::string what) {
  report->events.push_back({time_s, std::move(what)});
}

void JointRig::WatchDriveStop(RigRunReport* report) {
  // The drive brakes on its quick stop ramp and switches off; watch it (SYNCs keep its TPDO2
  // coming) for at most a second, then leave it as it is: no fault reset, no re-enable.
  const Clock::time_point begin = Clock::now();
  Clock::time_point next = begin;
  while (Clock::now() - begin < std::chrono::seconds(1)) {
    master_->RunUntil(next);
    drive_->Update(Clock::now());
    const epos2::Cia402State s = drive_->state();
    if (s == epos2::Cia402State::kSwitchOnDisabled || s == epos2::Cia402State::kFault) break;
    master_->SendSync();
    next += std::chrono::milliseconds(1);
  }
  report->final_drive_state = Text(epos2::Cia402StateName(drive_->state()));
  AddEvent(report, std::chrono::duration<double>(Clock::now() - control_start_).count(),
           "the drive reached \"" + report->final_drive_state + "\" " +
               Format("%.0f ms after the quick stop",
                      std::chrono::duration<double, std::milli>(Clock::now() - begin).count()));
}

void JointRig::Fill(RigRunReport* r) {
  r->fault = supervisor_.fault();
  r->fault_phase = fault_phase_;
  r->quick_stop_sent = quick_stop_sent_;
  r->quick_stop_tick = quick_stop_tick_;
  r->drive_missed_cycles = drive_->missed_cycles() - missed_cycles_at_start_;
  r->drive_rejected_setpoints = drive_->rejected_setpoints() - rejected_at_start_;
  r->drive_emcys = emcy_count_;
  r->drive_heartbeat_losses = heartbeat_losses_;
  r->sync_timeouts = sync_timeouts_;
  r->sensor = client_->stats();
  r->max_sensor_age_s = max_sensor_age_s_;
  r->max_drive_feedback_age_s = max_feedback_age_s_;
  for (std::size_t i = 0; i < seen_count_; ++i) {
    const SeenEvent& e = seen_[i];
    std::string what = std::string("master: ") + std::string(canopen::MasterEventKindName(e.kind)) +
                       " from node " + std::to_string(config_.drive.node_id);
    if (e.kind == canopen::MasterEventKind::kEmcy)
      what += Format(" (EMCY 0x%04X %s)", e.code, Text(epos2::Epos2ErrorCodeText(e.code)));
    AddEvent(r, e.time_s, std::move(what));
  }
}

RigRunReport JointRig::Run(const systems::Diagram& loop, double start_angle_rad, double duration_s,
                           bool reset_fault, RigTickObserver* observer,
                           realtime::StopRequest* stop) {
  if (!is_open()) throw std::logic_error("JointRig::Run() before Open()");
  if (!(duration_s >= 0 && std::isfinite(duration_s)))
    throw std::invalid_argument("JointRig::Run(): duration must be finite and >= 0");
  RigRunReport report;
  stop_ = stop;
  observer_ = observer;
  const double T = config_.period_s;
  auto elapsed = [&] {
    return control_start_ == Clock::time_point{}
               ? 0.0
               : std::chrono::duration<double>(Clock::now() - control_start_).count();
  };

  report.privileges = realtime::RealTimePrivileges::Request(config_.realtime);
  struct Release {
    const realtime::RealTimePrivilegeReport& r;
    ~Release() { realtime::RealTimePrivileges::Release(r); }
  } release{report.privileges};
  if (config_.require_realtime && !report.privileges.complete()) {
    report.outcome = RigRunOutcome::kPreflightFailed;
    report.message =
        "real-time privileges refused (realtime.require is true): " + report.privileges.Refused();
    return report;
  }

  report.preflight = Preflight(start_angle_rad, reset_fault);
  if (!report.preflight.ok()) {
    report.outcome = RigRunOutcome::kPreflightFailed;
    report.message = "pre-flight check failed: " + report.preflight.FirstFailure();
    return report;
  }

  // The loop's context; the controller and the world start at t = 0.
  std::unique_ptr<systems::Context> context = loop.CreateDefaultContext();
  systems::EventExecutor executor(context.get());
  context_ = context.get();
  executor_ = &executor;
  const long control_ticks = static_cast<long>(std::llround(duration_s / T)) + 1;
  realtime::TickLatencyRecord record(control_ticks + 16);
  if (observer_ != nullptr) observer_->Begin(*context_, control_ticks);

  // The tare: the joint held still, nobody touching the handle; before enabling when asked
  // (tare.when = disabled: the joint at rest by itself), else once the drive holds it.
  auto tare = [&]() -> bool {
    tare_powered_ = enabled_;
    phase_end_value_ =
        config_.SetpointKind() == safety::SetpointKind::kPosition ? start_angle_rad : 0.0;
    phase_duration_s_ = config_.tare_duration_s;
    RunPhase(Phase::kTare, static_cast<long>(std::llround(config_.tare_duration_s / T)), nullptr);
    report.tare_bias = tare_.Bias();
    report.tare_spread = tare_.Spread();
    report.tare_samples = tare_.samples();
    if (supervisor_.tripped() || stop_requested_) return true;  // handled below
    std::string problem = tare_.Check(config_.tare);
    if (problem.empty() && tare_max_velocity_ > config_.tare_max_velocity_rad_s)
      problem = Format(
          "the joint moved at up to %.4f rad/s during the tare, above "
          "tare.max_velocity = %.4f rad/s: it was not held still",
          tare_max_velocity_, config_.tare_max_velocity_rad_s);
    const double bias_torque = world::TorqueAboutJointAxis(config_.mapping, report.tare_bias);
    report.tare_joint_torque_nm = bias_torque;
    report.preflight.items.push_back(
        {"tare", problem.empty(),
         problem.empty()
             ? Format("drive %s; bias F = [%.3f, %.3f, %.3f] N, T = [%.4f, %.4f, %.4f] N m "
                      "(%.5f N m about the joint) from %ld records (spread %.4f)",
                      tare_powered_ ? "holding the joint" : "disabled", report.tare_bias.force_N[0],
                      report.tare_bias.force_N[1], report.tare_bias.force_N[2],
                      report.tare_bias.torque_Nm[0], report.tare_bias.torque_Nm[1],
                      report.tare_bias.torque_Nm[2], bias_torque, report.tare_samples,
                      report.tare_spread)
             : problem});
    if (!problem.empty()) {
      report.outcome = RigRunOutcome::kPreflightFailed;
      report.message = "pre-flight check failed: tare: " + problem;
      Fill(&report);
      Close();
      report.final_drive_state = Text(epos2::Cia402StateName(drive_->state()));
      return false;
    }
    sensor_->SetBias(report.tare_bias);
    sensor_->Update(Clock::now());
    return true;
  };
  if (config_.tare_when == JointRigConfig::TareWhen::kDisabled && !tare()) return report;

  if (!stop_requested_) {
    try {
      drive_->Enable();
      enabled_ = true;
    } catch (const std::exception& e) {
      report.outcome = RigRunOutcome::kPreflightFailed;
      report.message = std::string("enable failed: ") + e.what();
      Fill(&report);
      return report;
    }
    AddEvent(&report, -1, "drive enabled (operation enabled), holding its position");
    supervisor_.SetReference(HoldSetpoint());
    master_->RunUntil(Clock::now());
    DrainMasterEvents(-1);
    // Events of the start-up (the boot-up after NMT reset, the fault reset's EMCY 0x0000) are
    // not the run's.
    emcy_count_ = 0;
    heartbeat_losses_ = 0;
    boot_up_seen_ = false;
    seen_count_ = 0;
    missed_cycles_at_start_ = drive_->missed_cycles();
    rejected_at_start_ = drive_->rejected_setpoints();
  }

  // Position mode: move to the controller's start angle unless the first command is a step the
  // setpoint rate allows anyway.
  if (!stop_requested_ && config_.SetpointKind() == safety::SetpointKind::kPosition) {
    const double from = drive_->feedback().position_rad;
    const double distance = std::abs(start_angle_rad - from);
    if (distance > 0.5 * config_.limits.setpoint_rate * T) {
      // Minimum jerk peaks at 1.875 × the mean speed.
      phase_duration_s_ = std::max(0.2, 1.875 * distance / config_.approach_speed_rad_s);
      phase_start_value_ = from;
      phase_end_value_ = start_angle_rad;
      AddEvent(&report, -1,
               Format("approach: %.4f -> %.4f rad over %.3f s", from, start_angle_rad,
                      phase_duration_s_));
      RunPhase(Phase::kApproach, static_cast<long>(std::llround((phase_duration_s_ + 0.1) / T)) + 1,
               nullptr);
    } else {
      AddEvent(&report, -1,
               Format("no approach: the joint is %.6f rad from the start angle %.4f rad", distance,
                      start_angle_rad));
    }
  }

  if (!supervisor_.tripped() && !stop_requested_ &&
      config_.tare_when == JointRigConfig::TareWhen::kEnabled && !tare())
    return report;

  // The control loop.
  if (!supervisor_.tripped() && !stop_requested_) {
    AddEvent(&report, 0,
             Format("control loop: %ld ticks of %.6g s, %s pacing", control_ticks, T,
                    std::string(RigPacingName(config_.pacing)).c_str()));
    if (observer_ != nullptr) observer_->ControlLoopStarts();
    RunPhase(Phase::kControl, control_ticks, &record);
    report.control_start_monotonic_s =
        std::chrono::duration<double>(control_start_.time_since_epoch()).count();
    report.control_ticks = record.Summarize().ticks;
    report.controller_time_s = context_->time();
  }
  report.latency = record.Summarize();
  report.wake_up_ns = record.wake_up_ns();
  report.compute_ns = record.compute_ns();
  report.command_ns = record.command_ns();

  if (supervisor_.tripped()) {
    const safety::SafetyFault& f = supervisor_.fault();
    report.outcome = RigRunOutcome::kFault;
    report.message =
        std::string("safety fault (") + safety::SafetyFaultCauseName(f.cause) + "): " + f.message;
    AddEvent(
        &report, f.time_s,
        std::string("fault latched: ") + safety::SafetyFaultCauseName(f.cause) + ": " + f.message);
    AddEvent(
        &report, quick_stop_time_s_,
        Format("quick stop sent in tick %ld (t = %.4f s)", quick_stop_tick_, quick_stop_time_s_));
    WatchDriveStop(&report);
    Fill(&report);
    master_->SendNmt(canopen::NmtCommand::kEnterPreOperational, config_.drive.node_id);
    client_->StopStreaming();
    return report;
  }

  // A controlled stop: ramp to hold, then disable.
  const bool operator_stop = stop_requested_;
  if (operator_stop)
    AddEvent(&report, elapsed(),
             Format("stop requested (signal %d): controlled stop",
                    stop != nullptr ? stop->signal_number() : 0));
  phase_start_value_ = last_sent_setpoint_;
  phase_end_value_ = HoldSetpoint();
  phase_duration_s_ = config_.stop_ramp_s;
  stop_requested_ = false;
  RunPhase(Phase::kRamp, static_cast<long>(std::llround(config_.stop_ramp_s / T)) + 1, nullptr);
  if (supervisor_.tripped()) {
    const safety::SafetyFault& f = supervisor_.fault();
    report.outcome = RigRunOutcome::kFault;
    report.message = std::string("safety fault during the controlled stop (") +
                     safety::SafetyFaultCauseName(f.cause) + "): " + f.message;
    AddEvent(&report, f.time_s, report.message);
    WatchDriveStop(&report);
    Fill(&report);
    master_->SendNmt(canopen::NmtCommand::kEnterPreOperational, config_.drive.node_id);
    client_->StopStreaming();
    return report;
  }
  AddEvent(
      &report, elapsed(),
      Format("setpoint ramped from %.6g to hold %.6g %s over %.3g s", phase_start_value_,
             phase_end_value_, safety::SetpointUnit(config_.SetpointKind()), config_.stop_ramp_s));
  try {
    drive_->Disable();
    AddEvent(&report, elapsed(), "drive disabled (switch on disabled)");
  } catch (const std::exception& e) {
    AddEvent(&report, elapsed(), std::string("disable failed: ") + e.what());
  }
  enabled_ = false;
  report.final_drive_state = Text(epos2::Cia402StateName(drive_->state()));
  Fill(&report);
  report.outcome = operator_stop ? RigRunOutcome::kOperatorStop : RigRunOutcome::kCompleted;
  report.message =
      operator_stop
          ? Format("stopped by the operator at t = %.3f s: setpoint ramped to hold, drive disabled",
                   report.controller_time_s)
          : Format("completed %.3f s: setpoint ramped to hold, drive disabled",
                   report.controller_time_s);
  master_->SendNmt(canopen::NmtCommand::kEnterPreOperational, config_.drive.node_id);
  client_->StopStreaming();
  return report;
}

void JointRig::Close() {
  if (!is_open()) return;
  try {
    client_->StopStreaming();
  } catch (const std::exception&) {
  }
  try {
    const epos2::Cia402State s = drive_->state();
    if (s != epos2::Cia402State::kFault && s != epos2::Cia402State::kFaultReactionActive &&
        !supervisor_.tripped() && preflight_passed_) {
      if (enabled_) drive_->Disable();
      enabled_ = false;
      // A clean end: the drive stops watching our heartbeat (0x1016:01 = 0), or it faults with
      // 0x8130 as soon as this process exits and every next start would need --reset-fault —
      // which would make the reset a habit instead of an act. The next start writes it again.
      // After a fault the watch stays: if this process dies, the drive stops by itself.
      master_->WriteSdo(config_.drive.node_id, epos2::object::kConsumerHeartbeatTime, 0, 4);
    }
    master_->SendNmt(canopen::NmtCommand::kEnterPreOperational, config_.drive.node_id);
    master_->Flush();
  } catch (const std::exception&) {
  }
}

}  // namespace forcesync::hardware::rig
