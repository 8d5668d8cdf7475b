#include "emulation/rig_emulator.h"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "config/usage_error.h"
#include "hardware/can/can_uri.h"
#include "hardware/can/cannelloni_transport.h"
#include "hardware/epos2/cia402.h"
#include "hardware/netft/netft_error.h"
#include "hardware/netft/udp_endpoint.h"

namespace forcesync::emulation {

using config::UsageError;
using devices::DriveDemand;
using Clock = RigEmulator::Clock;

namespace {

constexpr auto kWorldStepCap = std::chrono::milliseconds(1);  // the loop wakes at least this often
constexpr std::string_view kPty = "slcan:pty";

struct Endpoint {
  std::string host;
  std::uint16_t port = 0;
};

Endpoint ParseEndpoint(const std::string& text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw UsageError("--netft '" + text + "': expected HOST:PORT (e.g. 127.0.0.1:49152)");
  Endpoint e;
  e.host = text.substr(0, colon);
  const std::string port = text.substr(colon + 1);
  unsigned value = 0;
  const auto r = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || r.ec != std::errc() || r.ptr != port.data() + port.size() || value > 65535)
    throw UsageError("--netft '" + text + "': port '" + port +
                     "' is not a UDP port 0..65535 (0: any free port)");
  e.port = static_cast<std::uint16_t>(value);
  try {
    hardware::netft::Ipv4Endpoint(e.host, e.port, "--netft host");
  } catch (const std::invalid_argument& ex) {
    throw UsageError("--netft '" + text + "': " + ex.what());
  }
  return e;
}

std::string_view DemandName(DriveDemand::Kind k) {
  switch (k) {
    case DriveDemand::Kind::kPowerOff:
      return "power-off";
    case DriveDemand::Kind::kPosition:
      return "position";
    case DriveDemand::Kind::kVelocity:
      return "velocity";
    case DriveDemand::Kind::kCurrent:
      return "current";
  }
  return "?";
}

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

Clock::duration FromSeconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

RigEmulator::RigEmulator(const RigEmulatorOptions& options, EmulatorEventLog& log)
    : options_(options), log_(log), timeline_(options.faults) {
  Setup(nullptr);
}

RigEmulator::RigEmulator(const RigEmulatorOptions& options,
                         std::unique_ptr<hardware::can::CanTransport> bus, EmulatorEventLog& log)
    : options_(options), log_(log), timeline_(options.faults) {
  if (!bus) throw std::invalid_argument("RigEmulator: no CAN transport");
  Setup(std::move(bus));
}

RigEmulator::~RigEmulator() {
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

void RigEmulator::Setup(std::unique_ptr<hardware::can::CanTransport> bus) {
  const RigEmulatorConfig& config = options_.config;
  try {
    config.Validate();
    mapping_ = config.Mapping();
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
  if (options_.duration_s && !(std::isfinite(*options_.duration_s) && *options_.duration_s > 0))
    throw UsageError("--duration " + std::to_string(*options_.duration_s) +
                     ": it must be a number of seconds > 0");
  const Endpoint netft = ParseEndpoint(options_.netft);
  try {
    physics_ = std::make_unique<SimulatedWristPhysics>(config.wrist);
  } catch (const std::exception& e) {
    throw UsageError(std::string("the simulated wrist: ") + e.what());
  }

  if (bus) {
    bus_ = std::move(bus);
  } else if (options_.can == kPty) {
    try {
      auto adapter = hardware::can::SlcanAdapterTransport::OnNewPseudoTerminal();
      adapter_ = adapter.get();
      bus_ = std::move(adapter);
    } catch (const std::exception& e) {
      throw UsageError("--can slcan:pty: no pseudo-terminal: " + std::string(e.what()));
    }
  } else {
    try {
      bus_ = hardware::can::OpenCanTransport(options_.can);
    } catch (const std::exception& e) {
      // The transport's messages name the URI already.
      throw UsageError("--can: " + std::string(e.what()));
    }
  }

  injector_ = std::make_unique<SdoAbortInjector>(
      *bus_, config.node_id, [this](hardware::canopen::ObjectAddress a, std::uint32_t code) {
        ++stats_.sdo_aborts_injected;
        EmulatorEventLog::Line(log_, Clock::now(), "fault", "sdo-abort-sent")
            .Unsigned("node", options_.config.node_id)
            .Object("object", a)
            .Hex("code", code, 8);
      });

  devices::Epos2EmulatorConfig drive;
  drive.node_id = config.node_id;
  drive.units = config.UnitConfig();
  try {
    drive_ = std::make_unique<devices::Epos2NodeEmulator>(
        *injector_, drive, *physics_,
        [this](const devices::Epos2EmulatorEvent& e) { OnDriveEvent(e); });
  } catch (const std::exception& e) {
    throw UsageError(std::string("the emulated EPOS2: ") + e.what());
  }

  devices::NetFtBoxEmulator::Options box;
  box.bind_host = netft.host;
  box.port = netft.port;
  box.rate_hz = config.netft_rate_hz;
  box.calibration = config.Calibration();
  box.range = {{config.range_force_n, config.range_force_n, config.range_force_n},
               {config.range_torque_nm, config.range_torque_nm, config.range_torque_nm}};
  box.max_latency = std::chrono::microseconds(1000000);
  box.seed = config.netft_seed;
  try {
    box_ = std::make_unique<devices::NetFtBoxEmulator>(box, [this](Clock::time_point) {
      return mapping_.WrenchOf(physics_->state().sensor_torque);
    });
  } catch (const std::exception& e) {
    throw UsageError("--netft " + options_.netft + ": " + e.what());
  }

  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) throw UsageError(std::string("eventfd failed: ") + std::strerror(errno));
}

std::string RigEmulator::can_endpoint() const {
  if (adapter_) return adapter_->slave_path();
  if (const auto* c = dynamic_cast<const hardware::can::CannelloniTransport*>(bus_.get())) {
    const std::string host = hardware::can::ParseCanUri(c->uri()).host;
    const bool loopback = host.rfind("127.", 0) == 0;
    return std::string(loopback ? "127.0.0.1" : "0.0.0.0") + ":" + std::to_string(c->local_port());
  }
  return bus_->uri();
}

std::string RigEmulator::netft_endpoint() const {
  return ParseEndpoint(options_.netft).host + ":" + std::to_string(box_->port());
}

void RigEmulator::RequestStop() {
  stop_.store(true);
  const std::uint64_t one = 1;
  const ssize_t ignored = ::write(wake_fd_, &one, sizeof one);
  (void)ignored;
}

// ------------------------------------------------------------------------------- drive events

void RigEmulator::OnDriveEvent(const devices::Epos2EmulatorEvent& e) {
  {
    EmulatorEventLog::Line line(log_, e.time, "epos2", e.kind);
    line.Unsigned("node", e.node);
    if (e.kind == "rpdo" || e.kind == "tpdo") {
      line.Hex("cob_id", e.address.index, 3).Int("pdo", e.value);
    } else if (e.kind == "sync") {
      line.Number("world_t", physics_->state().time);
    } else {
      if (e.address.index != 0 || e.address.subindex != 0) line.Object("object", e.address);
      line.Int("value", e.value);
      if (e.code != 0) line.Hex("code", e.code, e.kind.rfind("sdo", 0) == 0 ? 8 : 4);
      if (!e.detail.empty()) line.Text("detail", e.detail);
    }
  }
  if (e.kind == "sync" && physics_->started()) last_sync_world_time_ = physics_->state().time;
  if (e.kind == "402-state" &&
      e.value == static_cast<std::int64_t>(hardware::epos2::Cia402State::kOperationEnabled) &&
      !enabled_at_) {
    enabled_at_ = e.time;
    timeline_.Arm(FaultTimeBase::kEnable, e.time);
    if (options_.config.world_start == WorldStart::kEnable && !physics_->started()) {
      if (options_.config.world_start_delay_s == 0)
        StartWorld(e.time, "the drive was first enabled");
      else
        world_start_at_ = e.time + FromSeconds(options_.config.world_start_delay_s);
    }
  }
}

void RigEmulator::StartWorld(Clock::time_point at, const char* why) {
  physics_->Start();
  world_started_at_ = at;
  if (options_.config.world_log_period_s > 0) next_world_log_ = at;
  const auto& s = physics_->state();
  EmulatorEventLog::Line(log_, at, "world", "start")
      .Text("why", why)
      .Number("theta", s.angle)
      .Number("theta_h", s.intention);
}

// ------------------------------------------------------------------------------- faults

void RigEmulator::ApplyFault(const EmulatorFaultTimeline::Action& a, Clock::time_point now) {
  const EmulatorFault& f = *a.fault;
  ++stats_.faults_applied;
  EmulatorEventLog::Line(log_, now, "fault", a.clear ? "clear" : "apply")
      .Text("fault", f.text)
      .Text("what", EmulatorFaultKindName(f.kind));
  const auto latency = [](double ms) {
    return std::chrono::microseconds(static_cast<std::int64_t>(std::llround(ms * 1000.0)));
  };
  switch (f.kind) {
    case EmulatorFaultKind::kHeartbeatStop:
      if (a.clear)
        drive_->ResumeHeartbeat();
      else
        drive_->StopHeartbeat(now);
      break;
    case EmulatorFaultKind::kEmcy:
      drive_->InjectFault(f.error_code, now);
      break;
    case EmulatorFaultKind::kSdoSilence:
      drive_->SetSdoSilent(!a.clear);
      break;
    case EmulatorFaultKind::kSdoAbort:
      injector_->Arm(f.object, f.any_subindex, f.abort_code);
      break;
    case EmulatorFaultKind::kCanLatency:
      drive_->SetResponseLatency(a.clear ? Clock::duration::zero()
                                         : Clock::duration(latency(f.latency_ms)));
      break;
    case EmulatorFaultKind::kRdtDrop:
      box_faults_.drop_fraction = a.clear ? 0.0 : f.fraction;
      box_->SetFaults(box_faults_);
      break;
    case EmulatorFaultKind::kRdtReorder:
      box_faults_.reorder_fraction = a.clear ? 0.0 : f.fraction;
      box_->SetFaults(box_faults_);
      break;
    case EmulatorFaultKind::kSensorStall:
      box_faults_.stall = !a.clear;
      box_->SetFaults(box_faults_);
      break;
    case EmulatorFaultKind::kSensorSaturate:
      box_faults_.saturate = !a.clear;
      box_->SetFaults(box_faults_);
      break;
    case EmulatorFaultKind::kRdtLatency:
      box_faults_.latency = a.clear ? std::chrono::microseconds(0) : latency(f.latency_ms);
      box_->SetFaults(box_faults_);
      break;
  }
}

// ------------------------------------------------------------------------------- logging

void RigEmulator::LogBoxChanges(Clock::time_point now) {
  const devices::NetFtBoxEmulator::Stats s = box_->stats();
  const auto& o = last_box_;
  auto count = [&](std::uint64_t now_count, std::uint64_t then, const char* kind) {
    if (now_count == then) return;
    EmulatorEventLog::Line(log_, now, "netft", kind)
        .Unsigned("count", now_count - then)
        .Unsigned("total", now_count)
        .Unsigned("rdt_sequence", s.rdt_sequence);
  };
  if (s.start_requests != o.start_requests)
    EmulatorEventLog::Line(log_, now, "netft", "rdt-start")
        .Unsigned("requests", s.start_requests)
        .Bool("streaming", s.streaming);
  if (s.stop_requests != o.stop_requests)
    EmulatorEventLog::Line(log_, now, "netft", "rdt-stop").Unsigned("requests", s.stop_requests);
  if (s.bias_requests != o.bias_requests)
    EmulatorEventLog::Line(log_, now, "netft", "rdt-bias")
        .Unsigned("requests", s.bias_requests)
        .Number("tau", physics_->state().sensor_torque);
  count(s.bad_requests, o.bad_requests, "rdt-bad-request");
  if (s.records_sent != o.records_sent) {
    const hardware::netft::NetFtWrench w = mapping_.WrenchOf(physics_->state().sensor_torque);
    const int i = static_cast<int>(mapping_.axis());
    const double value = mapping_.force_axis() ? w.force_N[static_cast<std::size_t>(i)]
                                               : w.torque_Nm[static_cast<std::size_t>(i - 3)];
    EmulatorEventLog::Line(log_, now, "netft", "rdt-records")
        .Unsigned("count", s.records_sent - o.records_sent)
        .Unsigned("rdt_sequence", s.rdt_sequence)
        .Number(NetFtAxisMapping::AxisName(mapping_.axis()), value);
  }
  count(s.records_dropped, o.records_dropped, "rdt-dropped");
  count(s.records_reordered, o.records_reordered, "rdt-reordered");
  count(s.records_saturated, o.records_saturated, "rdt-saturated");
  count(s.delay_overflows, o.delay_overflows, "rdt-delay-overflow");
  count(s.send_failures, o.send_failures, "rdt-send-failed");
  count(s.schedule_slips, o.schedule_slips, "rdt-schedule-slip");
  if (s.streaming != o.streaming && s.start_requests == o.start_requests)
    EmulatorEventLog::Line(log_, now, "netft", "rdt-streaming").Bool("streaming", s.streaming);
  last_box_ = s;
}

void RigEmulator::LogCanChanges(Clock::time_point now) {
  if (adapter_) {
    const bool open = adapter_->channel_open();
    if (open != last_channel_open_ || adapter_->bitrate() != last_bitrate_) {
      EmulatorEventLog::Line(log_, now, "can", open ? "slcan-open" : "slcan-close")
          .Unsigned("bitrate", adapter_->bitrate());
      last_channel_open_ = open;
      last_bitrate_ = adapter_->bitrate();
    }
  }
  const hardware::can::CanTransportStats& s = bus_->stats();
  auto count = [&](std::uint64_t a, std::uint64_t b, const char* kind) {
    if (a != b) EmulatorEventLog::Line(log_, now, "can", kind).Unsigned("total", a);
  };
  count(s.errors, last_can_.errors, "errors");
  count(s.overruns, last_can_.overruns, "overruns");
  count(s.error_frames, last_can_.error_frames, "error-frames");
  count(s.sequence_gaps, last_can_.sequence_gaps, "sequence-gaps");
  last_can_ = s;
}

void RigEmulator::LogWorld(Clock::time_point now) {
  if (!physics_->started() || options_.config.world_log_period_s <= 0 || now < next_world_log_)
    return;
  const auto& s = physics_->state();
  EmulatorEventLog::Line line(log_, now, "world", "state");
  line.Number("world_t", s.time)
      .Number("theta", s.angle)
      .Number("thetadot", s.angular_velocity)
      .Number("tau", s.sensor_torque)
      .Number("tau_true", s.true_torque)
      .Number("theta_h", s.intention)
      .Number("current", s.motor_current)
      .Number("voltage", s.motor_voltage)
      .Text("demand", DemandName(s.demand.kind))
      .Number("setpoint", s.demand.value)
      .Number("drift_us", 1e6 * (s.time - Seconds(now - world_started_at_)));
  if (last_sync_world_time_ >= 0) {
    // The motion regulator's next tick at or after the SYNC reads the setpoint it applied.
    const auto& m = physics_->config().motion_regulator;
    const double k = std::ceil((last_sync_world_time_ - m.offset) / m.period - 1e-9);
    line.Number("sync_to_tick_us", 1e6 * (m.offset + k * m.period - last_sync_world_time_));
  }
  const auto period = FromSeconds(options_.config.world_log_period_s);
  next_world_log_ += period;
  if (next_world_log_ <= now) next_world_log_ = now + period;
}

// ------------------------------------------------------------------------------- the loop

Clock::time_point RigEmulator::Deadline(Clock::time_point now) const {
  Clock::time_point t = std::min(drive_->NextDeadline(), box_->next_deadline());
  t = std::min(t, timeline_.NextDue());
  if (world_start_at_) t = std::min(t, *world_start_at_);
  if (physics_->started()) {
    t = std::min(t, now + kWorldStepCap);
    t = std::min(t, next_world_log_);
  }
  if (options_.duration_s) t = std::min(t, origin_ + FromSeconds(*options_.duration_s));
  return t;
}

void RigEmulator::FillStats(Clock::time_point now) {
  stats_.drive = drive_->Snapshot();
  stats_.netft = box_->stats();
  stats_.can = bus_->stats();
  stats_.world_time_s = physics_->state().time;
  stats_.world_drift_s =
      physics_->started() ? stats_.world_time_s - Seconds(now - world_started_at_) : 0.0;
  stats_.log_lines = log_.lines();
}

RigEmulatorOutcome RigEmulator::Run() {
  origin_ = Clock::now();
  log_.set_origin(origin_);
  EmulatorEventLog::Line(log_, origin_, "emulator", "ready")
      .Text("rig", "wrist")
      .Text("can", options_.can)
      .Text("can_endpoint", can_endpoint())
      .Text("netft", netft_endpoint())
      .Unsigned("node", options_.config.node_id)
      .Text("world_start", options_.config.world_start == WorldStart::kBoot ? "boot" : "enable")
      .Unsigned("faults", options_.faults.size());
  timeline_.Arm(FaultTimeBase::kReady, origin_);
  if (options_.config.world_start == WorldStart::kBoot) {
    if (options_.config.world_start_delay_s == 0)
      StartWorld(origin_, "the emulator is ready (world.start = boot)");
    else
      world_start_at_ = origin_ + FromSeconds(options_.config.world_start_delay_s);
  }
  const Clock::time_point end =
      options_.duration_s ? origin_ + FromSeconds(*options_.duration_s) : Clock::time_point::max();
  RigEmulatorOutcome outcome;
  Clock::time_point last_poll = origin_;
  try {
    for (;;) {
      const Clock::time_point now = Clock::now();
      if (stop_.load()) {
        outcome.kind = RigEmulatorOutcome::Kind::kStopped;
        break;
      }
      if (now >= end) {
        outcome.kind = RigEmulatorOutcome::Kind::kDurationReached;
        break;
      }
      if (world_start_at_ && now >= *world_start_at_) {
        const Clock::time_point at = std::max(*world_start_at_, last_poll);
        drive_->Poll(at);  // the joint held up to the start instant
        world_start_at_.reset();
        StartWorld(at, "world.start_delay after world.start");
      }
      timeline_.RunDue(now, [&](const EmulatorFaultTimeline::Action& a) { ApplyFault(a, now); });
      if (physics_->started() && stats_.loop_passes > 0)
        stats_.longest_pass_gap_s = std::max(stats_.longest_pass_gap_s, Seconds(now - last_poll));
      drive_->Poll(now);
      last_poll = now;
      if (!physics_->status().ok()) {
        outcome.kind = RigEmulatorOutcome::Kind::kWorldFailed;
        outcome.message = physics_->status().message;
        break;
      }
      box_->Service(now);
      LogBoxChanges(now);
      LogCanChanges(now);
      LogWorld(now);
      if (world_observer_ && physics_->started()) world_observer_(physics_->state());
      ++stats_.loop_passes;
      log_.Flush();

      const Clock::time_point deadline = Deadline(now);
      const auto left = deadline - Clock::now();
      timespec ts{0, 0};
      if (left > Clock::duration::zero()) {
        const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
        ts.tv_sec = static_cast<time_t>(ns / 1000000000LL);
        ts.tv_nsec = static_cast<long>(ns % 1000000000LL);
      }
      pollfd fds[3] = {{bus_->fd(), POLLIN, 0}, {box_->fd(), POLLIN, 0}, {wake_fd_, POLLIN, 0}};
      const int n = ::ppoll(fds, 3, &ts, nullptr);
      if (n < 0 && errno != EINTR)
        throw std::runtime_error(std::string("ppoll failed: ") + std::strerror(errno));
      if (n > 0 && (fds[2].revents & POLLIN)) {
        std::uint64_t count = 0;
        const ssize_t ignored = ::read(wake_fd_, &count, sizeof count);
        (void)ignored;
      }
    }
  } catch (const std::exception& e) {
    outcome.kind = RigEmulatorOutcome::Kind::kDeviceFailed;
    outcome.message = e.what();
  }
  const Clock::time_point now = Clock::now();
  FillStats(last_poll);
  const char* why = "stopped";
  switch (outcome.kind) {
    case RigEmulatorOutcome::Kind::kStopped:
      why = "stop requested";
      break;
    case RigEmulatorOutcome::Kind::kDurationReached:
      why = "duration reached";
      break;
    case RigEmulatorOutcome::Kind::kWorldFailed:
      why = "the simulated world failed";
      break;
    case RigEmulatorOutcome::Kind::kDeviceFailed:
      why = "a device failed";
      break;
  }
  {
    EmulatorEventLog::Line line(log_, now, "emulator", "stop");
    line.Text("why", why);
    if (!outcome.message.empty()) line.Text("detail", outcome.message);
    line.Unsigned("syncs", stats_.drive.syncs)
        .Unsigned("rpdos", stats_.drive.rpdos)
        .Unsigned("tpdos", stats_.drive.tpdos)
        .Unsigned("sdo_requests", stats_.drive.sdo_requests)
        .Unsigned("emcys", stats_.drive.emcys_sent)
        .Unsigned("records_sent", stats_.netft.records_sent)
        .Unsigned("faults_applied", stats_.faults_applied)
        .Number("world_t", stats_.world_time_s)
        .Number("drift_us", 1e6 * stats_.world_drift_s)
        .Unsigned("loop_passes", stats_.loop_passes)
        .Number("longest_pass_gap_us", 1e6 * stats_.longest_pass_gap_s);
  }
  log_.Flush();
  stats_.log_lines = log_.lines();
  return outcome;
}

}  // namespace forcesync::emulation
