#include "hardware/rig/joint_rig.h"

#include <poll.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "hardware/epos2/epos2_error_codes.h"
#include "hardware/epos2/epos2_objects.h"
#include "hardware/netft/netft_status.h"
#include "hardware/realtime/real_time_privileges.h"
#include "hardware/rig/joint_mechanics.h"

namespace forcesync::hardware::rig {

using canopen::SdoSequence;
using epos2::Epos2Operation;
using realtime::TickResult;
using realtime::TickTiming;
using world::CommandDecision;

namespace {

const JointRigConfig& Checked(const JointRigConfig& c, bool common_only) {
  const std::vector<std::string> problems = common_only ? c.CommonProblems() : c.Problems();
  if (!problems.empty()) {
    std::string text = "the rig configuration is incomplete or wrong:";
    for (const std::string& p : problems) text += "\n  " + p;
    throw std::invalid_argument(text);
  }
  return c;
}

epos2::Epos2Config EffectiveDrive(const JointRigConfig& c, const epos2::Epos2Config& drive) {
  epos2::Epos2Config d = drive;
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

// "joint J (node N): " before a joint's own sentence when the rig has several; "" for one.
std::string Who(const std::string& name) { return name.empty() ? name : name + ": "; }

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

// Minimum-jerk blend 0 → 1 over s ∈ [0, 1].
double MinimumJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

// The pre-flight item a pre-flight phase decides.
const char* ItemOf(RigPhase phase) {
  switch (phase) {
    case RigPhase::kLimits:
      return "limits set";
    case RigPhase::kOperational:
      return "drive operational";
    case RigPhase::kFaultCheck:
      return "drive not in fault";
    case RigPhase::kSensorStreaming:
      return "sensor streaming";
    case RigPhase::kJointPosition:
      return "joint inside its limits";
    default:
      return "drive found and configured";
  }
}

const char* EndName(bool done, bool skipped, bool failed, bool stopped) {
  return done ? "done" : skipped ? "skipped" : failed ? "failed" : stopped ? "stopped" : "fault";
}

bool InFault(epos2::Cia402State s) {
  return s == epos2::Cia402State::kFault || s == epos2::Cia402State::kFaultReactionActive;
}

// The states in which the drive's power stage may be on (CiA 402: switched on and after).
bool Powered(epos2::Cia402State s) {
  return s == epos2::Cia402State::kSwitchedOn || s == epos2::Cia402State::kOperationEnabled ||
         s == epos2::Cia402State::kQuickStopActive;
}

std::string SignalName(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  return signal == 0 ? "a stop request" : "signal " + std::to_string(signal);
}

}  // namespace

JointRig::JointRig(const JointRigConfig& config)
    : config_(Checked(config, false)),
      mechanics_(std::make_unique<JointMechanics>(config.drive, config.limits, config.mapping,
                                                  config.period_s)) {}

JointRig::JointRig(const JointRigConfig& config, std::unique_ptr<RigMechanics> mechanics)
    : config_(Checked(config, true)), mechanics_(std::move(mechanics)) {
  if (!mechanics_ || mechanics_->joints().empty())
    throw std::invalid_argument("JointRig: a robot needs its mechanics and at least one joint");
}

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
  const std::vector<RigMechanics::Joint>& specs = mechanics_->joints();
  std::vector<std::unique_ptr<epos2::Epos2Drive>> drives;
  for (const RigMechanics::Joint& j : specs)
    drives.push_back(
        std::make_unique<epos2::Epos2Drive>(*master, EffectiveDrive(config_, j.drive)));
  auto client = std::make_unique<netft::NetFtClient>(config_.SensorOptions());
  auto sensor = std::make_unique<world::JointTorqueSensor>(*client, mechanics_->sensor_mapping());
  transport_ = std::move(transport);
  master_ = std::move(master);
  drives_ = std::move(drives);
  client_ = std::move(client);
  sensor_ = std::move(sensor);
  joints_.clear();
  for (std::size_t k = 0; k < specs.size(); ++k) {
    RigJoint j;
    j.drive = drives_[k].get();
    j.node_id = specs[k].drive.node_id;
    j.mode = specs[k].drive.mode;
    j.kind = SetpointKindOf(j.mode);
    if (specs.size() > 1)
      j.name = "joint " + std::to_string(k + 1) + " (node " + std::to_string(j.node_id) + ")";
    joints_.push_back(std::move(j));
  }
  setpoints_.assign(joints_.size(), 0.0);
  angles_.assign(joints_.size(), 0.0);
  samples_.assign(joints_.size(), safety::SafetySample{});
}

std::unique_ptr<systems::Diagram> JointRig::BuildWorld() {
  if (!is_open()) throw std::logic_error("JointRig::BuildWorld() before Open()");
  std::vector<epos2::Epos2Drive*> drives;
  for (const auto& d : drives_) drives.push_back(d.get());
  return mechanics_->BuildWorld(drives, *sensor_, *this, config_.period_s);
}

double JointRig::HoldSetpoint(const RigJoint& j) const {
  return j.kind == safety::SetpointKind::kPosition ? j.drive->feedback().position_rad : 0.0;
}

// ------------------------------------------------------------------------------ the loop of phases

double JointRig::SinceRunStart(Clock::time_point t) const {
  return std::chrono::duration<double>(t - run_start_).count();
}

bool JointRig::StopRequested(RigPhase phase) const {
  if (stop_ == nullptr) return false;
  // The stop ramp and the stop are the answer to a request: only a further one acts there.
  if (phase == RigPhase::kRamp || phase == RigPhase::kStop)
    return stop_->requests() > stop_requests_at_phase_start_;
  return stop_->requested();
}

void JointRig::RunPhases(RigPhase first, RigPhase last) {
  for (RigPhase p = first; p != RigPhase::kNone;) {
    const PhaseEnd end = RunPhase(p);
    if (p == last && (end == PhaseEnd::kDone || end == PhaseEnd::kSkipped)) break;
    p = Next(p, end);
  }
}

RigPhase JointRig::Next(RigPhase p, PhaseEnd end) const {
  switch (end) {
    case PhaseEnd::kFault:
      return p == RigPhase::kStop ? RigPhase::kNone : RigPhase::kStop;  // watch the quick stop
    case PhaseEnd::kFailed:
      return enabled_ && p != RigPhase::kStop ? RigPhase::kStop : RigPhase::kNone;
    case PhaseEnd::kStopped:
      if (p == RigPhase::kRamp) return RigPhase::kStop;  // cut short: watch the quick stop
      // Once enabled, the controlled stop; before, nothing moves that would need stopping.
      return enabled_ && p != RigPhase::kStop ? RigPhase::kRamp : RigPhase::kNone;
    case PhaseEnd::kDone:
    case PhaseEnd::kSkipped:
      break;
  }
  // The privileges and the pre-flight's phases follow one another in their (RigPhase's) order.
  if (p >= RigPhase::kPrivileges && p < RigPhase::kJointPosition)
    return static_cast<RigPhase>(static_cast<int>(p) + 1);
  const bool tare_disabled = config_.tare_when == JointRigConfig::TareWhen::kDisabled;
  switch (p) {
    case RigPhase::kJointPosition:
      return tare_disabled ? RigPhase::kTare : RigPhase::kEnable;
    case RigPhase::kTare:
      return enabled_ ? RigPhase::kControl : RigPhase::kEnable;
    case RigPhase::kEnable:
      return RigPhase::kApproach;
    case RigPhase::kApproach:
      return tare_disabled ? RigPhase::kControl : RigPhase::kTare;
    case RigPhase::kControl:
      return RigPhase::kRamp;
    case RigPhase::kRamp:
      return RigPhase::kStop;
    default:  // kStop, and kNone
      return RigPhase::kNone;
  }
}

JointRig::PhaseEnd JointRig::RunPhase(RigPhase phase) {
  phase_ = phase;
  phase_start_ = Clock::now();
  stop_requests_at_phase_start_ = stop_ != nullptr ? stop_->requests() : 0;
  PhaseEnd end = PhaseEnd::kStopped;
  // A request that came before the phase: nothing of it is begun.
  if (!StopRequested(phase)) {
    try {
      switch (Enter(phase, phase_start_)) {
        case Progress::kDone:
          end = PhaseEnd::kDone;
          break;
        case Progress::kSkipped:
          end = PhaseEnd::kSkipped;
          break;
        case Progress::kFailed:
          end = PhaseEnd::kFailed;
          break;
        case Progress::kContinue:
          end = IsPeriodic(phase) ? RunPeriodicPhase(phase) : RunEventDrivenPhase(phase);
          break;
      }
    } catch (const std::exception& e) {
      if (IsPreflight(phase))
        AddItem(phase, ItemOf(phase), false, e.what());
      else
        Failure(RigRunOutcome::kError, std::string(RigPhaseName(phase)) + ": " + e.what());
      end = PhaseEnd::kFailed;
    }
  }
  for (RigJoint& j : joints_) j.operation.reset();  // an operation left by a stop is abandoned
  const Clock::time_point now = Clock::now();

  // What the phase's end leaves to be recorded or done.
  if (phase == RigPhase::kTare && end != PhaseEnd::kStopped) end = FinishTare(end);
  if (phase == RigPhase::kControl && control_start_ != Clock::time_point{}) {
    report_.control_start_monotonic_s =
        std::chrono::duration<double>(control_start_.time_since_epoch()).count();
    report_.controller_time_s = context_->time();
  }
  if (phase == RigPhase::kRamp && end == PhaseEnd::kDone)
    for (const RigJoint& j : joints_)
      AddEvent(ControlTime(now),
               Who(j.name) + Format("setpoint ramped from %.6g to hold %.6g %s "
                                    "over %.3g s",
                                    j.phase_start_value, j.phase_end_value,
                                    safety::SetpointUnit(j.kind), config_.stop_ramp_s));
  if (phase == RigPhase::kJointPosition && end == PhaseEnd::kDone && loop_ != nullptr)
    PrepareLoop();
  if (end == PhaseEnd::kStopped) NoteStop(phase, now);
  if (end == PhaseEnd::kFault && fault_phase_[0] == '\0') fault_phase_ = RigPhaseName(phase).data();
  if ((end == PhaseEnd::kFailed || end == PhaseEnd::kStopped) && ended_in_.empty())
    ended_in_ = std::string(RigPhaseName(phase));
  report_.phases.push_back({std::string(RigPhaseName(phase)), SinceRunStart(phase_start_),
                            std::chrono::duration<double>(now - phase_start_).count(),
                            EndName(end == PhaseEnd::kDone, end == PhaseEnd::kSkipped,
                                    end == PhaseEnd::kFailed, end == PhaseEnd::kStopped)});
  last_phase_ = phase;
  phase_ = RigPhase::kNone;
  return end;
}

JointRig::PhaseEnd JointRig::RunEventDrivenPhase(RigPhase phase) {
  for (;;) {
    const Clock::time_point now = Clock::now();
    master_->Poll(now);
    wake_at_ = Clock::time_point::max();
    switch (Step(phase, now)) {
      case Progress::kContinue:
        break;
      case Progress::kDone:
        return PhaseEnd::kDone;
      case Progress::kSkipped:
        return PhaseEnd::kSkipped;
      case Progress::kFailed:
        return PhaseEnd::kFailed;
    }
    if (StopRequested(phase)) return PhaseEnd::kStopped;
    WaitForWork(std::min({master_->NextDeadline(), wake_at_, Clock::now() + kLongestWait}),
                phase == RigPhase::kSensorStreaming);
  }
}

void JointRig::WaitForWork(Clock::time_point until, bool sensor) {
  const Clock::time_point now = Clock::now();
  if (until <= now) return;
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(until - now).count();
  timespec ts{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
  pollfd fds[2] = {{transport_->fd(), POLLIN, 0}, {client_->fd(), POLLIN, 0}};
  // A signal ends the wait at once (EINTR): the stop request is looked at right after.
  ::ppoll(fds, sensor ? 2 : 1, &ts, nullptr);
}

JointRig::PhaseEnd JointRig::RunPeriodicPhase(RigPhase phase) {
  realtime::RealTimeRunner runner({std::chrono::duration_cast<std::chrono::nanoseconds>(
                                      std::chrono::duration<double>(config_.period_s))},
                                  phase == RigPhase::kControl ? record_.get() : nullptr);
  tick_end_ = PhaseEnd::kDone;
  const Clock::time_point start = Clock::now() + std::chrono::microseconds(200);
  if (phase == RigPhase::kControl) control_start_ = start;
  runner.Run(*this, start);
  return tick_end_;
}

void JointRig::NoteStop(RigPhase phase, Clock::time_point now) {
  const std::string name(RigPhaseName(phase));
  std::string action;
  if (IsPreflight(phase) || phase == RigPhase::kPrivileges) {
    action = "nothing was enabled: the run ended in the pre-flight";
  } else if (phase == RigPhase::kEnable) {
    // The enable's last controlword may have switched the power stage on: off again, at once.
    for (RigJoint& j : joints_) j.drive->RequestDisableVoltage(now);
    master_->Flush();
    action = "the enable was cut short: disable voltage sent, nothing moved";
  } else if (phase == RigPhase::kTare && !enabled_) {
    action = "nothing was enabled: the run ended in the tare";
  } else if (phase == RigPhase::kRamp) {
    action =
        "the stop ramp was cut short: quick stop sent, the drive brakes on its quick stop "
        "ramp (0x6085) and switches off";
  } else if (phase == RigPhase::kStop) {
    action = "the stop's wait was cut short: the drive was left to switch off by itself";
  } else {
    action = joints_.size() == 1
                 ? "controlled stop: the setpoint ramped to hold over stop.ramp, then the drive "
                   "disabled"
                 : "controlled stop: the setpoints ramped to hold over stop.ramp, then every "
                   "drive disabled";
  }
  RigStopRecord& s = report_.stop;
  if (!s.requested) {
    s.requested = true;
    s.signal = stop_ != nullptr ? stop_->signal_number() : 0;
    s.phase = name;
    s.time_s = SinceRunStart(now);
    s.action = action;
  } else {
    s.action += "; a further request in phase \"" + name + "\": " + action;
  }
  AddEvent(ControlTime(now),
           "stop requested (" + SignalName(s.signal) + ") in phase \"" + name + "\": " + action);
}

// ------------------------------------------------------------------------------ the phases

JointRig::Progress JointRig::Enter(RigPhase phase, Clock::time_point now) {
  read_stage_ = 0;
  const double T = config_.period_s;
  switch (phase) {
    case RigPhase::kNone:
      return Progress::kDone;
    case RigPhase::kPrivileges:
      report_.privileges = realtime::RealTimePrivileges::Request(config_.realtime);
      privileges_requested_ = true;
      if (config_.require_realtime && !report_.privileges.complete()) {
        Failure(RigRunOutcome::kPreflightFailed,
                "real-time privileges refused (realtime.require is true): " +
                    report_.privileges.Refused());
        return Progress::kFailed;
      }
      return Progress::kDone;
    case RigPhase::kLimits:
      AddItem(phase, "limits set", true, mechanics_->DescribeLimits());
      return Progress::kDone;
    case RigPhase::kBootWait:
      // A drive left in fault keeps its 402 state through the NMT reset communication that
      // starts the configuration, but not its error history: 0x1003 is in the communication
      // profile area, which that reset returns to its power-on values (CiA 301). So the last
      // error is read first, while it is still there (a drive that does not answer is left to
      // the boot wait's own, clearer, error).
      read_joint_ = 0;
      for (RigJoint& j : joints_) j.error_before_reset = 0;
      StartReads({SdoSequence::Read(epos2::object::kStatusword)}, now);
      return Progress::kContinue;
    case RigPhase::kFaultCheck:
      read_joint_ = 0;
      for (RigJoint& j : joints_) {
        j.in_fault = false;
        j.last_error.clear();
      }
      StartReads({SdoSequence::Read(epos2::object::kStatusword)}, now);
      return Progress::kContinue;
    case RigPhase::kSensorStreaming:
      sensor_deadline_ = now + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(config_.netft_start_timeout_s));
      client_->StartStreaming();
      sensor_->MarkStreamingStart(now);
      sensor_next_request_ = now + std::chrono::milliseconds(50);
      sensor_settled_at_ = Clock::time_point::max();
      return Progress::kContinue;
    case RigPhase::kJointPosition:
      read_joint_ = 0;
      StartReads({SdoSequence::Read(epos2::object::kPositionActual, true)}, now);
      return Progress::kContinue;
    case RigPhase::kTare:
      // The joints held still, nobody touching the handle: before enabling when asked
      // (tare.when = disabled: the joints at rest by themselves), else while the drives hold them.
      tare_powered_ = enabled_;
      for (RigJoint& j : joints_)
        j.phase_end_value = j.kind == safety::SetpointKind::kPosition ? j.start_rad : 0.0;
      phase_duration_s_ = config_.tare_duration_s;
      phase_ticks_ = std::max(1L, static_cast<long>(std::llround(config_.tare_duration_s / T)));
      return Progress::kContinue;
    case RigPhase::kApproach:
      return EnterApproach();
    case RigPhase::kControl:
      AddEvent(0, Format("control loop: %ld ticks of %.6g s, %s pacing", control_ticks_, T,
                         std::string(RigPacingName(config_.pacing)).c_str()));
      if (observer_ != nullptr) observer_->ControlLoopStarts();
      phase_ticks_ = std::max(1L, control_ticks_);
      return Progress::kContinue;
    case RigPhase::kRamp:
      for (RigJoint& j : joints_) {
        j.phase_start_value = j.last_sent;
        j.phase_end_value = HoldSetpoint(j);
      }
      phase_duration_s_ = config_.stop_ramp_s;
      phase_ticks_ = static_cast<long>(std::llround(config_.stop_ramp_s / T)) + 1;
      return Progress::kContinue;
    case RigPhase::kStop:
      // After a fault (or the operator's quick stop) the drives brake by themselves: watch them;
      // else disable them.
      watch_stop_ = mechanics_->tripped() || quick_stop_sent_;
      watch_next_sync_ = now;
      return Progress::kContinue;
    case RigPhase::kSdoConfiguration:
    case RigPhase::kPdoMapping:
    case RigPhase::kOperational:
    case RigPhase::kEnable:
      return Progress::kContinue;  // the drives' operations begin at the first step
  }
  return Progress::kDone;
}

JointRig::Progress JointRig::Step(RigPhase phase, Clock::time_point now) {
  switch (phase) {
    case RigPhase::kBootWait:
      return StepBootWait(now);
    case RigPhase::kSdoConfiguration:
      return StepSdoConfiguration(now);
    case RigPhase::kPdoMapping: {
      const Progress p = StepDrives(Epos2Operation::Kind::kPdoMapping, now);
      if (p == Progress::kFailed) AddItem(phase, ItemOf(phase), false, drive_error_);
      if (p == Progress::kDone) {
        std::string nodes;
        for (const RigJoint& j : joints_)
          nodes += (nodes.empty() ? "" : ", ") +
                   Format("node %u \"%s\"", j.node_id, j.device_name.c_str());
        AddItem(phase, ItemOf(phase), true,
                Format("%s on %s: identity checked, %s, every start-up object written and read "
                       "back, PDOs mapped",
                       nodes.c_str(), config_.can_uri.c_str(),
                       std::string(epos2::Epos2ModeName(joints_[0].mode)).c_str()));
      }
      return p;
    }
    case RigPhase::kOperational: {
      const Progress p = StepDrives(Epos2Operation::Kind::kOperational, now);
      if (p == Progress::kFailed) AddItem(phase, ItemOf(phase), false, drive_error_);
      if (p == Progress::kDone)
        AddItem(phase, ItemOf(phase), true, "NMT operational, heartbeat received");
      return p;
    }
    case RigPhase::kFaultCheck:
      return StepFaultCheck(now);
    case RigPhase::kSensorStreaming:
      return StepSensorStreaming(now);
    case RigPhase::kJointPosition:
      return StepJointPosition(now);
    case RigPhase::kEnable: {
      const Progress p = StepDrives(Epos2Operation::Kind::kEnable, now);
      if (p == Progress::kFailed) {
        Failure(RigRunOutcome::kPreflightFailed, "enable failed: " + drive_error_);
        // Whatever the enable reached (switched on: the power stage may be on), off again.
        for (RigJoint& j : joints_) j.drive->RequestDisableVoltage(now);
      }
      return p == Progress::kDone ? FinishEnable(now) : p;
    }
    case RigPhase::kStop:
      return StepStop(now);
    default:
      return Progress::kDone;
  }
}

JointRig::Progress JointRig::StepDrives(Epos2Operation::Kind kind, Clock::time_point now,
                                        bool only_in_fault, bool every_joint) {
  bool all_done = true, failed = false;
  for (RigJoint& j : joints_) {
    if (only_in_fault && !j.in_fault) continue;
    if (!j.operation) {
      j.operation = std::make_unique<Epos2Operation>(*j.drive, kind);
      j.operation->Begin(now);
    }
    switch (j.operation->Step(now)) {
      case Epos2Operation::Status::kFailed:
        if (!every_joint) {
          drive_error_ = Who(j.name) + j.operation->error();
          return Progress::kFailed;
        }
        failed = true;  // the others go on: each drive's own operation ends by itself
        break;
      case Epos2Operation::Status::kDone:
        break;
      default:
        all_done = false;
        wake_at_ = std::min(wake_at_, j.operation->wake_at());
    }
  }
  if (!all_done) return Progress::kContinue;
  if (failed) {
    drive_error_.clear();
    for (const RigJoint& j : joints_)
      if (j.operation && j.operation->status() == Epos2Operation::Status::kFailed)
        drive_error_ += (drive_error_.empty() ? "" : "; ") + Who(j.name) + j.operation->error();
  }
  for (RigJoint& j : joints_) j.operation.reset();
  return failed ? Progress::kFailed : Progress::kDone;
}

void JointRig::StartReads(std::vector<SdoSequence::Item> steps, Clock::time_point now) {
  reads_ = std::make_unique<SdoSequence>(*master_, joints_[read_joint_].node_id, std::move(steps));
  reads_->Begin(now);
}

bool JointRig::NextJointReads(std::vector<SdoSequence::Item> steps, Clock::time_point now) {
  if (++read_joint_ >= joints_.size()) return false;
  read_stage_ = 0;
  StartReads(std::move(steps), now);
  return true;
}

JointRig::Progress JointRig::StepBootWait(Clock::time_point now) {
  while (read_joint_ < joints_.size()) {
    const SdoSequence::Status s = reads_->Step(now);
    if (s == SdoSequence::Status::kInProgress) return Progress::kContinue;
    RigJoint& j = joints_[read_joint_];
    if (read_stage_ == 0 && s == SdoSequence::Status::kDone &&
        InFault(epos2::DecodeStatusword(static_cast<std::uint16_t>(reads_->value(0))))) {
      StartReads({SdoSequence::Read({0x1003, 1})}, now);
      read_stage_ = 1;
      return Progress::kContinue;
    }
    if (read_stage_ == 1 && s == SdoSequence::Status::kDone)
      j.error_before_reset = static_cast<std::uint16_t>(reads_->value(0) & 0xFFFF);
    if (NextJointReads({SdoSequence::Read(epos2::object::kStatusword)}, now))
      return Progress::kContinue;
  }
  configuration_begun_ = true;  // the NMT reset communication goes out now
  const Progress p = StepDrives(Epos2Operation::Kind::kBootWait, now);
  if (p == Progress::kFailed)
    AddItem(RigPhase::kBootWait, ItemOf(RigPhase::kBootWait), false, drive_error_);
  return p;
}

JointRig::Progress JointRig::StepSdoConfiguration(Clock::time_point now) {
  if (read_stage_ == 0) {
    const Progress p = StepDrives(Epos2Operation::Kind::kConfiguration, now);
    if (p == Progress::kFailed)
      AddItem(RigPhase::kSdoConfiguration, ItemOf(RigPhase::kSdoConfiguration), false,
              drive_error_);
    if (p != Progress::kDone) return p;
    read_joint_ = 0;
    StartReads({SdoSequence::ReadString(epos2::object::kDeviceName)}, now);
    read_stage_ = 1;
  }
  for (;;) {
    const SdoSequence::Status s = reads_->Step(now);
    if (s == SdoSequence::Status::kInProgress) return Progress::kContinue;
    joints_[read_joint_].device_name =
        s == SdoSequence::Status::kDone ? reads_->text(0) : "(device name not readable)";
    if (!NextJointReads({SdoSequence::ReadString(epos2::object::kDeviceName)}, now)) break;
    read_stage_ = 1;
  }
  return Progress::kDone;
}

JointRig::Progress JointRig::StepFaultCheck(Clock::time_point now) {
  const RigPhase phase = RigPhase::kFaultCheck;
  // Each node's 402 state, read by SDO (nothing moves), and a faulted one's last error.
  while (read_joint_ < joints_.size()) {
    const SdoSequence::Status s = reads_->Step(now);
    if (s == SdoSequence::Status::kInProgress) return Progress::kContinue;
    RigJoint& j = joints_[read_joint_];
    if (read_stage_ == 0) {
      if (s == SdoSequence::Status::kFailed) {
        AddItem(phase, ItemOf(phase), false, Who(j.name) + reads_->error());
        return Progress::kFailed;
      }
      j.statusword = static_cast<std::uint16_t>(reads_->value(0));
      j.in_fault = InFault(epos2::DecodeStatusword(j.statusword));
      if (j.in_fault && j.error_before_reset != 0)
        j.last_error = Format("0x%04X %s", j.error_before_reset,
                              Text(epos2::Epos2ErrorCodeText(j.error_before_reset)));
      if (j.in_fault && j.error_before_reset == 0) {
        StartReads({SdoSequence::Read({0x1003, 1})}, now);
        read_stage_ = 1;
        return Progress::kContinue;
      }
    } else if (s == SdoSequence::Status::kDone) {
      // 0x0000: the history was cleared (an earlier start's NMT reset): the error is unknown.
      const auto code = static_cast<std::uint16_t>(reads_->value(0) & 0xFFFF);
      if (code != 0)
        j.last_error = Format("0x%04X %s", code, Text(epos2::Epos2ErrorCodeText(code)));
    }
    if (NextJointReads({SdoSequence::Read(epos2::object::kStatusword)}, now))
      return Progress::kContinue;
  }
  std::string states, faults;
  for (const RigJoint& j : joints_) {
    const epos2::Cia402State state = epos2::DecodeStatusword(j.statusword);
    if (j.in_fault)
      faults += (faults.empty() ? "" : "; ") + Who(j.name) + "the drive is in fault (last error " +
                (j.last_error.empty() ? std::string("unknown") : j.last_error) + ")";
    else
      states += (states.empty() ? "" : "; ") + Who(j.name) +
                Format("state \"%s\" (statusword 0x%04X)", Text(epos2::Cia402StateName(state)),
                       j.statusword);
  }
  if (faults.empty()) {
    AddItem(phase, ItemOf(phase), true, states);
    return Progress::kDone;
  }
  if (!reset_fault_) {
    AddItem(phase, ItemOf(phase), false,
            faults +
                ": find and remove the cause, then run again with --reset-fault (a restart "
                "after a fault is an explicit act)");
    return Progress::kFailed;
  }
  const Progress p = StepDrives(Epos2Operation::Kind::kFaultReset, now, true);
  if (p == Progress::kFailed) AddItem(phase, ItemOf(phase), false, drive_error_);
  if (p == Progress::kDone) {
    std::string was = faults;
    for (std::size_t at = was.find(" is in fault"); at != std::string::npos;
         at = was.find(" is in fault", at))
      was.replace(at, 12, " was in fault");
    AddItem(phase, ItemOf(phase), true, was + "; reset as asked (--reset-fault)");
  }
  return p;
}

JointRig::Progress JointRig::StepSensorStreaming(Clock::time_point now) {
  const RigPhase phase = RigPhase::kSensorStreaming;
  client_->Poll(std::chrono::microseconds(0));
  if (!client_->has_sample()) {
    if (now >= sensor_deadline_) {
      AddItem(phase, ItemOf(phase), false,
              Format("no record from the Net F/T at %s within %.3g s of the streaming request "
                     "(%llu socket errors: is the box on, at this address, on this network?)",
                     client_->endpoint().c_str(), config_.netft_start_timeout_s,
                     static_cast<unsigned long long>(client_->stats().socket_errors)));
      return Progress::kFailed;
    }
    if (now >= sensor_next_request_) {
      client_->StartStreaming();  // a start request is one datagram and may be lost
      sensor_next_request_ += std::chrono::milliseconds(50);
    }
    wake_at_ = std::min(sensor_next_request_, sensor_deadline_);
    return Progress::kContinue;
  }
  // Let a few records come to judge the status on a settled stream.
  if (sensor_settled_at_ == Clock::time_point::max())
    sensor_settled_at_ = now + std::chrono::milliseconds(20);
  if (now < sensor_settled_at_) {
    wake_at_ = sensor_settled_at_;
    return Progress::kContinue;
  }
  sensor_->Update(now);
  const std::uint32_t status = sensor_->reading().status;
  if (ConditionOf(status) != safety::SensorCondition::kOk) {
    AddItem(phase, ItemOf(phase), false,
            "the Net F/T reports status 0x" + Format("%08X", status) + ": " +
                netft::DescribeNetFtStatus(status));
    return Progress::kFailed;
  }
  AddItem(phase, ItemOf(phase), true,
          Format("records from %s, status healthy, |F| = %.3f N, tau = %.4f N m (untared)",
                 client_->endpoint().c_str(), sensor_->reading().force_n,
                 sensor_->reading().torque_nm));
  return Progress::kDone;
}

JointRig::Progress JointRig::StepJointPosition(Clock::time_point now) {
  const RigPhase phase = RigPhase::kJointPosition;
  while (read_joint_ < joints_.size()) {
    const SdoSequence::Status s = reads_->Step(now);
    if (s == SdoSequence::Status::kInProgress) return Progress::kContinue;
    const RigJoint& j = joints_[read_joint_];
    const std::string inside =
        (j.name.empty() ? std::string("joint") : j.name) + " inside its limits";
    const std::string reachable =
        (j.name.empty() ? std::string() : j.name + ": ") + "start angle reachable";
    if (s == SdoSequence::Status::kFailed) {
      AddItem(phase, inside, false, reads_->error());
      return Progress::kFailed;
    }
    const safety::SafetyLimits& l = mechanics_->joints()[read_joint_].limits;
    const double angle = j.drive->units().CountsToPosition(reads_->value(0));
    angles_[read_joint_] = angle;
    const double start = j.start_rad;
    if (angle < l.angle_min_rad || angle > l.angle_max_rad) {
      AddItem(phase, inside, false,
              Format("the joint is at %.4f rad, outside [%.4f, %.4f] rad: move it inside by hand "
                     "(drive disabled) before the run",
                     angle, l.angle_min_rad, l.angle_max_rad));
      return Progress::kFailed;
    }
    AddItem(
        phase, inside, true,
        Format("at %.4f rad, inside [%.4f, %.4f] rad", angle, l.angle_min_rad, l.angle_max_rad));
    if (start < l.angle_min_rad || start > l.angle_max_rad) {
      AddItem(phase, reachable, false,
              Format("the controller starts at %.4f rad, outside the angle limits [%.4f, %.4f] "
                     "rad",
                     start, l.angle_min_rad, l.angle_max_rad));
      return Progress::kFailed;
    }
    if (j.kind == safety::SetpointKind::kPosition) {
      AddItem(phase, reachable, true,
              Format("the joint will move %.4f rad to the controller's start angle %.4f rad at "
                     "<= %.3g rad/s",
                     start - angle, start, config_.approach_speed_rad_s));
    } else if (std::abs(angle - start) > config_.start_tolerance_rad) {
      AddItem(phase, reachable, false,
              Format("the joint is at %.4f rad, %.4f rad from the controller's start angle %.4f "
                     "rad, more than start.tolerance = %.4f rad: in %s mode the rig does not "
                     "move it there; move it by hand (drive disabled)",
                     angle, angle - start, start, config_.start_tolerance_rad,
                     safety::SetpointKindName(j.kind)));
      return Progress::kFailed;
    } else {
      AddItem(phase, reachable, true,
              Format("the joint is %.4f rad from the controller's start angle", angle - start));
    }
    if (NextJointReads({SdoSequence::Read(epos2::object::kPositionActual, true)}, now))
      return Progress::kContinue;
  }
  // The robot as a whole, at the angles read and at the start angles (the arm: its hand).
  for (std::size_t k = 0; k < joints_.size(); ++k) setpoints_[k] = joints_[k].start_rad;
  const RigMechanics::StartCheck check = mechanics_->CheckStart(angles_, setpoints_);
  if (!check.name.empty() && !AddItem(phase, check.name, check.ok, check.detail))
    return Progress::kFailed;
  preflight_passed_ = true;
  return Progress::kDone;
}

JointRig::Progress JointRig::FinishEnable(Clock::time_point now) {
  enabled_ = true;
  AddEvent(-1, joints_.size() == 1
                   ? std::string("drive enabled (operation enabled), holding its position")
                   : "every drive enabled (operation enabled), holding its position");
  master_->Poll(now);
  DrainMasterEvents(-1);
  // Events of the start-up (the boot-up after NMT reset, the fault reset's EMCY 0x0000) are not
  // the run's.
  seen_count_ = 0;
  for (std::size_t k = 0; k < joints_.size(); ++k) {
    RigJoint& j = joints_[k];
    mechanics_->SetReference(static_cast<int>(k), HoldSetpoint(j));
    j.last_sent = HoldSetpoint(j);
    j.emcy_count = 0;
    j.heartbeat_losses = 0;
    j.boot_up_seen = false;
    j.missed_cycles_at_start = j.drive->missed_cycles();
    j.rejected_at_start = j.drive->rejected_setpoints();
  }
  return Progress::kDone;
}

JointRig::Progress JointRig::EnterApproach() {
  // Position mode: move to the controller's start angles unless every first command is a step
  // the setpoint rate allows anyway. The joints move together, over the longest joint's time.
  if (joints_[0].kind != safety::SetpointKind::kPosition) return Progress::kSkipped;
  const double T = config_.period_s;
  bool far = false;
  double longest = 0.0;
  for (std::size_t k = 0; k < joints_.size(); ++k) {
    RigJoint& j = joints_[k];
    j.phase_start_value = j.drive->feedback().position_rad;
    j.phase_end_value = j.start_rad;
    const double distance = std::abs(j.start_rad - j.phase_start_value);
    far = far || distance > 0.5 * mechanics_->joints()[k].limits.setpoint_rate * T;
    longest = std::max(longest, distance);
  }
  if (!far) {
    for (const RigJoint& j : joints_)
      AddEvent(-1, Who(j.name) + Format("no approach: the joint is %.6f rad from the start angle "
                                        "%.4f rad",
                                        std::abs(j.start_rad - j.phase_start_value), j.start_rad));
    return Progress::kSkipped;
  }
  // Minimum jerk peaks at 1.875 × the mean speed.
  phase_duration_s_ = std::max(0.2, 1.875 * longest / config_.approach_speed_rad_s);
  for (const RigJoint& j : joints_)
    AddEvent(-1, Who(j.name) + Format("approach: %.4f -> %.4f rad over %.3f s", j.phase_start_value,
                                      j.start_rad, phase_duration_s_));
  phase_ticks_ = static_cast<long>(std::llround((phase_duration_s_ + 0.1) / T)) + 1;
  return Progress::kContinue;
}

JointRig::PhaseEnd JointRig::FinishTare(PhaseEnd end) {
  report_.tare_bias = tare_.Bias();
  report_.tare_spread = tare_.Spread();
  report_.tare_samples = tare_.samples();
  if (end != PhaseEnd::kDone) return end;
  std::string problem = tare_.Check(config_.tare);
  if (problem.empty() && tare_max_velocity_ > config_.tare_max_velocity_rad_s)
    problem = Format(
        "the joint moved at up to %.4f rad/s during the tare, above tare.max_velocity = %.4f "
        "rad/s: it was not held still",
        tare_max_velocity_, config_.tare_max_velocity_rad_s);
  double angles[8] = {};
  for (std::size_t k = 0; k < joints_.size() && k < 8; ++k)
    angles[k] = joints_[k].drive->feedback().position_rad;
  double bias_at_controller = 0.0;
  const std::string bias_text = mechanics_->DescribeTareBias(
      report_.tare_bias, std::span<const double>(angles, std::min<std::size_t>(joints_.size(), 8)),
      &bias_at_controller);
  report_.tare_joint_torque_nm = bias_at_controller;
  if (!problem.empty()) {
    AddItem(RigPhase::kTare, "tare", false, problem);
    return PhaseEnd::kFailed;
  }
  AddItem(RigPhase::kTare, "tare", true,
          Format("%s; bias F = [%.3f, %.3f, %.3f] N, T = [%.4f, %.4f, %.4f] N m (%s) from %ld "
                 "records (spread %.4f)",
                 tare_powered_ ? (joints_.size() == 1 ? "drive holding the joint"
                                                      : "drives holding the joints")
                               : (joints_.size() == 1 ? "drive disabled" : "drives disabled"),
                 report_.tare_bias.force_N[0], report_.tare_bias.force_N[1],
                 report_.tare_bias.force_N[2], report_.tare_bias.torque_Nm[0],
                 report_.tare_bias.torque_Nm[1], report_.tare_bias.torque_Nm[2], bias_text.c_str(),
                 report_.tare_samples, report_.tare_spread));
  sensor_->SetBias(report_.tare_bias);
  sensor_->Update(Clock::now());
  return PhaseEnd::kDone;
}

JointRig::Progress JointRig::StepStop(Clock::time_point now) {
  if (watch_stop_) {
    // The drives brake on their quick stop ramps and switch off; watch them (SYNCs keep their
    // TPDO2 coming) for at most a second, then leave them as they are: no fault reset, no
    // re-enable.
    bool all_off = true;
    for (RigJoint& j : joints_) {
      j.drive->Update(now);
      const epos2::Cia402State s = j.drive->state();
      all_off = all_off &&
                (s == epos2::Cia402State::kSwitchOnDisabled || s == epos2::Cia402State::kFault);
    }
    if (all_off || now - phase_start_ >= std::chrono::seconds(1)) {
      for (RigJoint& j : joints_) {
        AddEvent(ControlTime(now),
                 (j.name.empty() ? std::string("the drive") : j.name) + " reached \"" +
                     std::string(Text(epos2::Cia402StateName(j.drive->state()))) + "\" " +
                     Format("%.0f ms after the quick stop",
                            std::chrono::duration<double, std::milli>(now - phase_start_).count()));
        // A drive that has not switched off within the second: its power stage off, at once.
        if (Powered(j.drive->state())) j.drive->RequestDisableVoltage(now);
      }
      master_->Flush();
      stop_incomplete_ = !all_off;
      enabled_ = !all_off;
      return Progress::kDone;
    }
    if (now >= watch_next_sync_) {
      master_->SendSync();
      watch_next_sync_ = std::max(watch_next_sync_ + std::chrono::milliseconds(1), now);
    }
    wake_at_ = watch_next_sync_;
    return Progress::kContinue;
  }
  // Every drive's disable runs to its own end, whatever another's does.
  const Progress p = StepDrives(Epos2Operation::Kind::kDisable, now, false, true);
  if (p == Progress::kContinue) return p;
  AddEvent(ControlTime(now),
           p == Progress::kDone
               ? std::string(joints_.size() == 1 ? "drive disabled (switch on disabled)"
                                                 : "every drive disabled (switch on disabled)")
               : "disable failed: " + drive_error_);
  if (p == Progress::kFailed) {
    // Whatever a failed disable left on: the power stage off by the shortest transition, and
    // Close() keeps that drive's watch of our heartbeat.
    for (RigJoint& j : joints_) j.drive->RequestDisableVoltage(now);
    master_->Flush();
    stop_incomplete_ = true;
  }
  enabled_ = p == Progress::kFailed;
  return Progress::kDone;  // a disable that failed is recorded, not a failure of the run
}

// ------------------------------------------------------------------------------ items, failures

bool JointRig::AddItem(RigPhase phase, std::string name, bool ok, std::string detail) {
  report_.preflight.items.push_back(
      {std::move(name), ok, std::move(detail), std::string(RigPhaseName(phase))});
  if (!ok)
    Failure(RigRunOutcome::kPreflightFailed,
            "pre-flight check failed: " + report_.preflight.FirstFailure());
  return ok;
}

void JointRig::Failure(RigRunOutcome outcome, std::string message) {
  if (failed_) return;  // the first failure is the run's
  failed_ = true;
  failure_outcome_ = outcome;
  failure_message_ = std::move(message);
}

// ------------------------------------------------------------------------------ the tick

void JointRig::DrainMasterEvents(double time_s) {
  canopen::MasterEvent e;
  while (master_->PopEvent(&e)) {
    RigJoint* j = nullptr;
    for (RigJoint& candidate : joints_)
      if (candidate.node_id == e.node) j = &candidate;
    if (j == nullptr) continue;
    std::uint16_t code = 0;
    switch (e.kind) {
      case canopen::MasterEventKind::kEmcy:
        code = e.emcy.error_code;
        if (code == 0) continue;  // "error reset or no error"
        ++j->emcy_count;
        j->last_emcy_code = code;
        break;
      case canopen::MasterEventKind::kHeartbeatLost:
        ++j->heartbeat_losses;
        break;
      case canopen::MasterEventKind::kBootUp:
        j->boot_up_seen = true;
        break;
      case canopen::MasterEventKind::kNmtStateChanged:
      case canopen::MasterEventKind::kHeartbeatResumed:
        break;
    }
    if (seen_count_ < seen_.size()) seen_[seen_count_++] = {time_s, e.kind, code, j->node_id};
  }
}

void JointRig::FillSample(const RigJoint& j, double time_s, double setpoint, Clock::time_point now,
                          safety::SafetySample* out) const {
  safety::SafetySample& s = *out;
  s = safety::SafetySample{};
  s.tick = tick_;
  s.time_s = time_s;
  s.setpoint = setpoint;
  const epos2::Epos2Feedback& f = j.drive->feedback();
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
  s.drive_operation_enabled = f.state == epos2::Cia402State::kOperationEnabled && !j.boot_up_seen;
  s.drive_state =
      j.boot_up_seen ? "boot-up (the drive restarted)" : Text(epos2::Cia402StateName(f.state));
  s.drive_heartbeat_lost = master_->node_status(j.node_id).heartbeat_lost;
  s.drive_emcy_count = j.emcy_count;
  s.drive_emcy_code = j.last_emcy_code;
  s.drive_emcy_text = Text(epos2::Epos2ErrorCodeText(j.last_emcy_code));
  s.consecutive_deadline_misses = consecutive_misses_;
}

void JointRig::QuickStop(double time_s) {
  if (quick_stop_sent_) return;
  for (RigJoint& j : joints_) j.drive->RequestQuickStop(Clock::now());  // RPDO2, flushed at once
  quick_stop_sent_ = true;
  quick_stop_tick_ = tick_;
  quick_stop_time_s_ = time_s;
}

CommandDecision JointRig::Review(double time_s, std::span<const double> setpoints) {
  if (mechanics_->tripped()) return {CommandDecision::Action::kNone};
  if (setpoints.size() != joints_.size())
    throw std::logic_error("JointRig::Review: one setpoint per joint expected");
  const Clock::time_point now = Clock::now();
  for (std::size_t k = 0; k < joints_.size(); ++k)
    FillSample(joints_[k], time_s, setpoints[k], now, &samples_[k]);
  if (mechanics_->Check(samples_)) return {CommandDecision::Action::kSend};
  return {CommandDecision::Action::kQuickStop};
}

void JointRig::Sent(const CommandDecision& decision, std::span<const double> setpoints,
                    bool accepted) {
  switch (decision.action) {
    case CommandDecision::Action::kSend:
      if (accepted) {
        for (std::size_t k = 0; k < joints_.size() && k < setpoints.size(); ++k)
          joints_[k].last_sent = setpoints[k];
      } else {
        command_refused_ = true;
        mechanics_->Trip(safety::SafetyFaultCause::kRunError, tick_, tick_time_s_,
                         "the drive class or the bus refused the command (a value its object "
                         "cannot hold, or a full transmit queue)",
                         -1, std::numeric_limits<double>::quiet_NaN());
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
    const bool fresh = master_->RunUntil(
        [&] {
          for (const RigJoint& j : joints_)
            if (!j.drive->feedback_fresh()) return false;
          return true;
        },
        until);
    if (!fresh) {
      sync_missed_ = true;
      ++sync_timeouts_;
    }
    now = Clock::now();
  } else {
    master_->Poll(now);
  }
  for (RigJoint& j : joints_) j.drive->Update(now);
  DrainMasterEvents(tick_time_s_);
  sensor_->Update(now);
  // The deadline-miss limit is the control loop's: there the controller's discrete time is
  // real time, and a late tick is a late command. The approach, the tare and the stop ramp
  // follow the rig's own precomputed setpoints (the drive holds the last one through a late
  // tick) and are watched by every other check; their misses are counted (sync_timeouts), not
  // held against the limit.
  consecutive_misses_ =
      phase_ != RigPhase::kControl
          ? 0
          : timing.consecutive_misses + (sync_missed_ && !timing.deadline_missed ? 1 : 0);
  const double age = sensor_->reading().age_s;
  if (age > max_sensor_age_s_) max_sensor_age_s_ = age;
  for (const RigJoint& j : joints_) {
    const auto& f = j.drive->feedback();
    if (f.motion_count > 0) {
      const double fa = std::chrono::duration<double>(now - f.motion_time).count();
      if (fa > max_feedback_age_s_) max_feedback_age_s_ = fa;
    }
  }
}

void JointRig::EndCycle() {
  if (config_.pacing == RigPacing::kClock)
    master_->SendSync();
  else
    master_->Flush();
}

void JointRig::SendPhaseSetpoints(double time_s) {
  const CommandDecision d = Review(time_s, setpoints_);
  bool accepted = true;
  if (d.action == CommandDecision::Action::kSend)
    for (std::size_t k = 0; k < joints_.size(); ++k)
      accepted = (joints_[k].mode == epos2::Epos2Mode::kCurrent
                      ? joints_[k].drive->SendCurrentSetpoint(setpoints_[k])
                      : joints_[k].drive->SendSetpoint(setpoints_[k])) &&
                 accepted;
  else if (d.action == CommandDecision::Action::kQuickStop)
    QuickStop(time_s);
  Sent(d, setpoints_, accepted);
}

void JointRig::Fill(RigRunReport* r) {
  r->fault = mechanics_->fault();
  r->fault_phase = fault_phase_;
  r->fault_node_id = mechanics_->tripped() ? mechanics_->fault_node_id() : 0;
  r->quick_stop_sent = quick_stop_sent_;
  r->quick_stop_tick = quick_stop_tick_;
  r->drive_missed_cycles = 0;
  r->drive_rejected_setpoints = 0;
  r->drive_emcys = 0;
  r->drive_heartbeat_losses = 0;
  for (const RigJoint& j : joints_) {
    r->drive_missed_cycles += j.drive->missed_cycles() - j.missed_cycles_at_start;
    r->drive_rejected_setpoints += j.drive->rejected_setpoints() - j.rejected_at_start;
    r->drive_emcys += j.emcy_count;
    r->drive_heartbeat_losses += j.heartbeat_losses;
  }
  r->sync_timeouts = sync_timeouts_;
  r->sensor = client_->stats();
  r->max_sensor_age_s = max_sensor_age_s_;
  r->max_drive_feedback_age_s = max_feedback_age_s_;
  for (std::size_t i = 0; i < seen_count_; ++i) {
    const SeenEvent& e = seen_[i];
    std::string what = std::string("master: ") + std::string(canopen::MasterEventKindName(e.kind)) +
                       " from node " + std::to_string(e.node);
    if (e.kind == canopen::MasterEventKind::kEmcy)
      what += Format(" (EMCY 0x%04X %s)", e.code, Text(epos2::Epos2ErrorCodeText(e.code)));
    r->events.push_back({e.time_s, std::move(what)});
  }
}

void JointRig::AddEvent(double time_s, std::string what) {
  report_.events.push_back({time_s, std::move(what)});
}

double JointRig::ControlTime(Clock::time_point now) const {
  return control_start_ == Clock::time_point{}
             ? -1.0
             : std::chrono::duration<double>(now - control_start_).count();
}

TickResult JointRig::Tick(const TickTiming& timing) {
  tick_ = timing.tick;
  tick_time_s_ = static_cast<double>(timing.tick) * config_.period_s;
  BeginCycle(timing, timing.woke);
  Progress progress = Progress::kDone;
  switch (phase_) {
    case RigPhase::kControl:
      progress = TickControl();
      break;
    case RigPhase::kApproach:
    case RigPhase::kRamp:
      progress = TickProfile();
      break;
    case RigPhase::kTare:
      progress = TickTare();
      break;
    default:
      break;
  }
  EndCycle();
  if (phase_ == RigPhase::kControl && observer_ != nullptr)
    observer_->OnSupervisor(tick_time_s_, mechanics_->fault());
  TickResult result;
  result.finished = true;
  if (mechanics_->tripped()) {
    if (fault_phase_[0] == '\0') fault_phase_ = RigPhaseName(phase_).data();
    tick_end_ = PhaseEnd::kFault;
  } else if (StopRequested(phase_)) {
    // A further request during the stop ramp: the operator insists; the quick stop is the
    // drive's own fastest stop. Elsewhere the phase ends here and the controlled stop follows.
    if (phase_ == RigPhase::kRamp) QuickStop(tick_time_s_);
    tick_end_ = PhaseEnd::kStopped;
  } else if (progress == Progress::kDone) {
    tick_end_ = PhaseEnd::kDone;
  } else {
    result.finished = false;
  }
  result.command_sent = Clock::now();
  result.deadline_missed = sync_missed_;
  return result;
}

JointRig::Progress JointRig::TickControl() {
  try {
    const systems::EventStatus status = executor_->Tick(tick_time_s_);
    if (!status.ok) {
      mechanics_->Trip(safety::SafetyFaultCause::kNonFinite, tick_, tick_time_s_,
                       status.message.c_str());
      QuickStop(tick_time_s_);
    }
  } catch (const std::exception& e) {
    mechanics_->Trip(safety::SafetyFaultCause::kRunError, tick_, tick_time_s_, e.what());
    QuickStop(tick_time_s_);
  }
  if (observer_ != nullptr) observer_->OnTick(*context_);
  // The last tick is k = phase_ticks_ − 1 (t = duration).
  return tick_ + 1 >= phase_ticks_ ? Progress::kDone : Progress::kContinue;
}

JointRig::Progress JointRig::TickProfile() {
  const double s = phase_duration_s_ > 0 ? tick_time_s_ / phase_duration_s_ : 1.0;
  const double blend = phase_ == RigPhase::kApproach ? MinimumJerk(s) : std::clamp(s, 0.0, 1.0);
  for (std::size_t k = 0; k < joints_.size(); ++k)
    setpoints_[k] = joints_[k].phase_start_value +
                    (joints_[k].phase_end_value - joints_[k].phase_start_value) * blend;
  SendPhaseSetpoints(tick_time_s_);
  return tick_ + 1 >= phase_ticks_ ? Progress::kDone : Progress::kContinue;
}

JointRig::Progress JointRig::TickTare() {
  if (tare_powered_) {
    for (std::size_t k = 0; k < joints_.size(); ++k) setpoints_[k] = joints_[k].phase_end_value;
    SendPhaseSetpoints(tick_time_s_);
  }
  const world::JointTorqueReading& r = sensor_->reading();
  if (r.has_sample && r.rdt_sequence != tare_last_sequence_) {
    tare_.Add(sensor_->raw());
    tare_last_sequence_ = r.rdt_sequence;
  }
  for (const RigJoint& j : joints_)
    tare_max_velocity_ = std::max(tare_max_velocity_, std::abs(j.drive->feedback().velocity_rad_s));
  return tick_ + 1 >= phase_ticks_ ? Progress::kDone : Progress::kContinue;
}

// ------------------------------------------------------------------------------ the run

void JointRig::BeginRun(realtime::StopRequest* stop, std::span<const double> start_angles_rad,
                        bool reset_fault) {
  if (start_angles_rad.size() != joints_.size())
    throw std::invalid_argument("JointRig: " + std::to_string(start_angles_rad.size()) +
                                " start angles for " + std::to_string(joints_.size()) + " joints");
  for (std::size_t k = 0; k < joints_.size(); ++k) joints_[k].start_rad = start_angles_rad[k];
  report_ = RigRunReport{};
  failed_ = false;
  failure_outcome_ = RigRunOutcome::kError;
  failure_message_.clear();
  ended_in_.clear();
  last_phase_ = RigPhase::kNone;
  preflight_passed_ = false;
  stop_incomplete_ = false;
  record_.reset();
  control_start_ = Clock::time_point{};
  stop_ = stop;
  reset_fault_ = reset_fault;
  run_start_ = Clock::now();
}

void JointRig::PrepareLoop() {
  // The loop's context; the controller and the world start at t = 0.
  context_ = loop_->CreateDefaultContext();
  executor_ = std::make_unique<systems::EventExecutor>(context_.get());
  control_ticks_ = static_cast<long>(std::llround(duration_s_ / config_.period_s)) + 1;
  record_ = std::make_unique<realtime::TickLatencyRecord>(control_ticks_ + 16);
  if (observer_ != nullptr) {
    observer_->Prepare(*context_, *executor_);
    observer_->Begin(*context_, control_ticks_);
  }
}

PreflightReport JointRig::Preflight(std::span<const double> start_angles_rad, bool reset_fault,
                                    realtime::StopRequest* stop) {
  if (!is_open()) {
    PreflightReport report;
    report.items.push_back({"rig open", false, "JointRig::Open() was not called", ""});
    return report;
  }
  BeginRun(stop, start_angles_rad, reset_fault);
  loop_ = nullptr;
  RunPhases(RigPhase::kLimits, RigPhase::kJointPosition);
  PreflightReport report = report_.preflight;
  report.phase = ended_in_.empty() ? std::string(RigPhaseName(last_phase_)) : ended_in_;
  report.stop = report_.stop;
  return report;
}

RigRunReport JointRig::Run(const systems::Diagram& loop, std::span<const double> start_angles_rad,
                           double duration_s, bool reset_fault, RigTickObserver* observer,
                           realtime::StopRequest* stop) {
  if (!is_open()) throw std::logic_error("JointRig::Run() before Open()");
  if (!(duration_s >= 0 && std::isfinite(duration_s)))
    throw std::invalid_argument("JointRig::Run(): duration must be finite and >= 0");
  BeginRun(stop, start_angles_rad, reset_fault);
  loop_ = &loop;
  observer_ = observer;
  duration_s_ = duration_s;
  privileges_requested_ = false;
  RunPhases(RigPhase::kPrivileges, RigPhase::kStop);
  Conclude();
  if (privileges_requested_) realtime::RealTimePrivileges::Release(report_.privileges);
  return report_;
}

void JointRig::Conclude() {
  RigRunReport& r = report_;
  const bool past_preflight = record_ != nullptr && preflight_passed_;
  if (past_preflight) {
    r.latency = record_->Summarize();
    r.control_ticks = r.latency.ticks;
    r.wake_up_ns = record_->wake_up_ns();
    r.compute_ns = record_->compute_ns();
    r.command_ns = record_->command_ns();
  }
  if (mechanics_->tripped()) {
    const safety::SafetyFault& f = mechanics_->fault();
    const bool in_ramp = std::string_view(fault_phase_) == RigPhaseName(RigPhase::kRamp);
    r.outcome = RigRunOutcome::kFault;
    r.message =
        std::string(in_ramp ? "safety fault during the controlled stop (" : "safety fault (") +
        safety::SafetyFaultCauseName(f.cause) + "): " + f.message;
    AddEvent(f.time_s, std::string("fault latched: ") + safety::SafetyFaultCauseName(f.cause) +
                           ": " + f.message);
    AddEvent(quick_stop_time_s_, Format("quick stop sent in tick %ld (t = %.4f s)",
                                        quick_stop_tick_, quick_stop_time_s_));
    r.phase = fault_phase_;
  } else if (failed_) {
    r.outcome = failure_outcome_;
    r.message = failure_message_;
    r.phase = ended_in_;
  } else if (r.stop.requested) {
    r.outcome = RigRunOutcome::kOperatorStop;
    r.message =
        "stopped by the operator (" + SignalName(r.stop.signal) + ") in phase \"" + r.stop.phase +
        "\"" +
        (r.controller_time_s > 0 ? Format(" at t = %.3f s", r.controller_time_s) : std::string()) +
        ": " + r.stop.action;
    r.phase = r.stop.phase;
  } else {
    r.outcome = RigRunOutcome::kCompleted;
    r.message = Format(joints_.size() == 1
                           ? "completed %.3f s: setpoint ramped to hold, drive disabled"
                           : "completed %.3f s: setpoints ramped to hold, every drive disabled",
                       r.controller_time_s);
    r.phase = std::string(RigPhaseName(last_phase_));
  }
  if (past_preflight) {
    Fill(&r);
    r.final_drive_state.clear();
    for (const RigJoint& j : joints_) {
      r.final_drive_state += (r.final_drive_state.empty() ? "" : "; ") + Who(j.name) +
                             Text(epos2::Cia402StateName(j.drive->state()));
      master_->SendNmt(canopen::NmtCommand::kEnterPreOperational, j.node_id);
    }
    try {
      client_->StopStreaming();
    } catch (const std::exception&) {
    }
  }
}

void JointRig::Close() {
  if (!is_open()) return;
  try {
    client_->StopStreaming();
  } catch (const std::exception&) {
  }
  // Whatever ended the run, no drive is left powered: one whose power stage may still be on (a
  // stop that did not finish, a disable that failed) is disabled now (blocking; not the tick).
  for (RigJoint& j : joints_) {
    if (!Powered(j.drive->state())) continue;
    try {
      j.drive->Disable();
    } catch (const std::exception&) {
    }
  }
  bool any_in_fault = false;
  for (const RigJoint& j : joints_) any_in_fault = any_in_fault || InFault(j.drive->state());
  const bool clean =
      !any_in_fault && !mechanics_->tripped() && preflight_passed_ && !stop_incomplete_;
  const bool undo_configuration =
      !preflight_passed_ && configuration_begun_ && !mechanics_->tripped();
  for (RigJoint& j : joints_) {
    try {
      if (clean && !Powered(j.drive->state())) {
        // A clean end: the drive stops watching our heartbeat (0x1016:01 = 0), or it faults with
        // 0x8130 as soon as this process exits and every next start would need --reset-fault —
        // which would make the reset a habit instead of an act. The next start writes it again.
        // After a fault, or with a drive not known to be off, the watch stays: if this process
        // dies, the drive stops by itself.
        master_->WriteSdo(j.node_id, epos2::object::kConsumerHeartbeatTime, 0, 4);
        master_->SendNmt(canopen::NmtCommand::kEnterPreOperational, j.node_id);
      } else if (undo_configuration) {
        // A pre-flight that began the configuration and did not pass (it failed, or a stop
        // request ended it): the configuration written so far — the watch of our heartbeat among
        // it — goes back to the drive's own values by one NMT command, with nothing to wait for.
        // The 402 state stays as it was (a drive in fault stays in fault).
        master_->SendNmt(canopen::NmtCommand::kResetCommunication, j.node_id);
      } else {
        master_->SendNmt(canopen::NmtCommand::kEnterPreOperational, j.node_id);
      }
      master_->Flush();
    } catch (const std::exception&) {
    }
  }
  enabled_ = false;
  if (undo_configuration) configuration_begun_ = false;
}

}  // namespace forcesync::hardware::rig
