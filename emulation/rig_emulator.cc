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
#include "emulation/wrist_rig_physics.h"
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

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

Clock::duration FromSeconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

EmulatedRig WristEmulatedRig(const RigEmulatorConfig& config) {
  EmulatedRig rig;
  rig.name = "wrist";
  NetFtAxisMapping mapping;
  try {
    config.Validate();
    mapping = config.Mapping();
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
  try {
    rig.physics = std::make_unique<WristRigPhysics>(config.wrist, mapping);
  } catch (const std::exception& e) {
    throw UsageError(std::string("the simulated wrist: ") + e.what());
  }
  devices::Epos2EmulatorConfig drive;
  drive.node_id = config.node_id;
  drive.units = config.UnitConfig();
  rig.nodes.push_back(drive);
  rig.shared = config;
  return rig;
}

RigEmulator::RigEmulator(const RigEmulatorOptions& options, EmulatedRig rig, EmulatorEventLog& log)
    : options_(options), log_(log), rig_(std::move(rig)), timeline_(options.faults) {
  Setup(nullptr);
}

RigEmulator::RigEmulator(const RigEmulatorOptions& options, EmulatedRig rig,
                         std::unique_ptr<hardware::can::CanTransport> bus, EmulatorEventLog& log)
    : options_(options), log_(log), rig_(std::move(rig)), timeline_(options.faults) {
  if (!bus) throw std::invalid_argument("RigEmulator: no CAN transport");
  Setup(std::move(bus));
}

RigEmulator::~RigEmulator() {
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

std::vector<std::uint8_t> RigEmulator::node_ids() const {
  std::vector<std::uint8_t> ids;
  for (const devices::Epos2EmulatorConfig& n : rig_.nodes) ids.push_back(n.node_id);
  return ids;
}

void RigEmulator::CheckFaultNodes() const {
  std::string ids;
  for (const std::uint8_t id : node_ids()) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
  for (const EmulatorFault& f : options_.faults) {
    if (!f.node) continue;
    bool found = false;
    for (const std::uint8_t id : node_ids()) found = found || id == *f.node;
    if (!found)
      throw UsageError("--fault '" + f.text + "': node " + std::to_string(*f.node) +
                       " is not on the emulated bus; its node ids: " + ids);
  }
}

template <class Act>
void RigEmulator::ForFaultNodes(const EmulatorFault& fault, Act act) {
  for (std::size_t i = 0; i < drives_.size(); ++i)
    if (!fault.node || *fault.node == rig_.nodes[i].node_id) act(i);
}

void RigEmulator::Setup(std::unique_ptr<hardware::can::CanTransport> bus) {
  const EmulatorSharedConfig& config = rig_.shared;
  if (!rig_.physics || rig_.nodes.empty() ||
      static_cast<int>(rig_.nodes.size()) != rig_.physics->joints() ||
      rig_.nodes.size() > CanBusFanout::kMaxPorts)
    throw std::invalid_argument("RigEmulator: the rig needs a world and one node per joint (1.." +
                                std::to_string(CanBusFanout::kMaxPorts) + ")");
  for (std::size_t i = 0; i < rig_.nodes.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (rig_.nodes[i].node_id == rig_.nodes[j].node_id)
        throw UsageError("the emulated nodes " + std::to_string(j + 1) + " and " +
                         std::to_string(i + 1) + " have the same node id " +
                         std::to_string(rig_.nodes[i].node_id) + "; each needs its own (1..127)");
  CheckFaultNodes();
  if (options_.duration_s && !(std::isfinite(*options_.duration_s) && *options_.duration_s > 0))
    throw UsageError("--duration " + std::to_string(*options_.duration_s) +
                     ": it must be a number of seconds > 0");
  const Endpoint netft = ParseEndpoint(options_.netft);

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

  fanout_ = std::make_unique<CanBusFanout>(*bus_, rig_.nodes.size());
  for (std::size_t i = 0; i < rig_.nodes.size(); ++i) {
    const std::uint8_t id = rig_.nodes[i].node_id;
    injectors_.push_back(std::make_unique<SdoAbortInjector>(
        fanout_->port(i), id, [this, id](hardware::canopen::ObjectAddress a, std::uint32_t code) {
          ++stats_.sdo_aborts_injected;
          EmulatorEventLog::Line(log_, Clock::now(), "fault", "sdo-abort-sent")
              .Unsigned("node", id)
              .Object("object", a)
              .Hex("code", code, 8);
        }));
    try {
      drives_.push_back(std::make_unique<devices::Epos2NodeEmulator>(
          *injectors_.back(), rig_.nodes[i], rig_.physics->joint(static_cast<int>(i)),
          [this](const devices::Epos2EmulatorEvent& e) { OnDriveEvent(e); }));
    } catch (const std::exception& e) {
      throw UsageError(std::string("the emulated EPOS2: ") + e.what());
    }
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
    box_ = std::make_unique<devices::NetFtBoxEmulator>(
        box, [this](Clock::time_point) { return rig_.physics->SensorWrench(); });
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
      line.Number("world_t", rig_.physics->time());
    } else {
      if (e.address.index != 0 || e.address.subindex != 0) line.Object("object", e.address);
      line.Int("value", e.value);
      if (e.code != 0) line.Hex("code", e.code, e.kind.rfind("sdo", 0) == 0 ? 8 : 4);
      if (!e.detail.empty()) line.Text("detail", e.detail);
    }
  }
  if (e.kind == "sync" && rig_.physics->started()) last_sync_world_time_ = rig_.physics->time();
  if (e.kind == "402-state" &&
      e.value == static_cast<std::int64_t>(hardware::epos2::Cia402State::kOperationEnabled) &&
      !enabled_at_) {
    enabled_at_ = e.time;
    timeline_.Arm(FaultTimeBase::kEnable, e.time);
    if (rig_.shared.world_start == WorldStart::kEnable && !rig_.physics->started()) {
      if (rig_.shared.world_start_delay_s == 0)
        StartWorld(e.time, "the drive was first enabled");
      else
        world_start_at_ = e.time + FromSeconds(rig_.shared.world_start_delay_s);
    }
  }
}

void RigEmulator::StartWorld(Clock::time_point at, const char* why) {
  rig_.physics->Start();
  world_started_at_ = at;
  if (rig_.shared.world_log_period_s > 0) next_world_log_ = at;
  EmulatorEventLog::Line line(log_, at, "world", "start");
  line.Text("why", why);
  rig_.physics->LogStart(line);
}

// ------------------------------------------------------------------------------- faults

void RigEmulator::ApplyFault(const EmulatorFaultTimeline::Action& a, Clock::time_point now) {
  const EmulatorFault& f = *a.fault;
  ++stats_.faults_applied;
  {
    EmulatorEventLog::Line line(log_, now, "fault", a.clear ? "clear" : "apply");
    line.Text("fault", f.text).Text("what", EmulatorFaultKindName(f.kind));
    if (f.node) line.Unsigned("node", *f.node);
  }
  const auto latency = [](double ms) {
    return std::chrono::microseconds(static_cast<std::int64_t>(std::llround(ms * 1000.0)));
  };
  switch (f.kind) {
    case EmulatorFaultKind::kHeartbeatStop:
      ForFaultNodes(f, [&](std::size_t i) {
        if (a.clear)
          drives_[i]->ResumeHeartbeat();
        else
          drives_[i]->StopHeartbeat(now);
      });
      break;
    case EmulatorFaultKind::kEmcy:
      ForFaultNodes(f, [&](std::size_t i) { drives_[i]->InjectFault(f.error_code, now); });
      break;
    case EmulatorFaultKind::kSdoSilence:
      ForFaultNodes(f, [&](std::size_t i) { drives_[i]->SetSdoSilent(!a.clear); });
      break;
    case EmulatorFaultKind::kSdoAbort:
      ForFaultNodes(
          f, [&](std::size_t i) { injectors_[i]->Arm(f.object, f.any_subindex, f.abort_code); });
      break;
    case EmulatorFaultKind::kCanLatency:
      ForFaultNodes(f, [&](std::size_t i) {
        drives_[i]->SetResponseLatency(a.clear ? Clock::duration::zero()
                                               : Clock::duration(latency(f.latency_ms)));
      });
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
  if (s.bias_requests != o.bias_requests) {
    EmulatorEventLog::Line line(log_, now, "netft", "rdt-bias");
    line.Unsigned("requests", s.bias_requests);
    rig_.physics->LogSensorLoad(line);
  }
  count(s.bad_requests, o.bad_requests, "rdt-bad-request");
  if (s.records_sent != o.records_sent) {
    EmulatorEventLog::Line line(log_, now, "netft", "rdt-records");
    line.Unsigned("count", s.records_sent - o.records_sent)
        .Unsigned("rdt_sequence", s.rdt_sequence);
    rig_.physics->LogSensorAxes(line);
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
  const RigPhysics& physics = *rig_.physics;
  if (!physics.started() || rig_.shared.world_log_period_s <= 0 || now < next_world_log_) return;
  EmulatorEventLog::Line line(log_, now, "world", "state");
  line.Number("world_t", physics.time());
  physics.LogState(line);
  line.Number("drift_us", 1e6 * (physics.time() - Seconds(now - world_started_at_)));
  if (last_sync_world_time_ >= 0) {
    // The motion regulator's next tick at or after the SYNC reads the setpoint it applied.
    const auto& m = physics.regulator();
    const double k = std::ceil((last_sync_world_time_ - m.offset) / m.period - 1e-9);
    line.Number("sync_to_tick_us", 1e6 * (m.offset + k * m.period - last_sync_world_time_));
  }
  const auto period = FromSeconds(rig_.shared.world_log_period_s);
  next_world_log_ += period;
  if (next_world_log_ <= now) next_world_log_ = now + period;
}

// ------------------------------------------------------------------------------- the loop

Clock::time_point RigEmulator::Deadline(Clock::time_point now) const {
  Clock::time_point t = box_->next_deadline();
  for (const auto& d : drives_) t = std::min(t, d->NextDeadline());
  t = std::min(t, timeline_.NextDue());
  if (world_start_at_) t = std::min(t, *world_start_at_);
  if (rig_.physics->started()) {
    t = std::min(t, now + kWorldStepCap);
    t = std::min(t, next_world_log_);
  }
  if (options_.duration_s) t = std::min(t, origin_ + FromSeconds(*options_.duration_s));
  return t;
}

void RigEmulator::FillStats(Clock::time_point now) {
  stats_.nodes.clear();
  for (const auto& d : drives_) stats_.nodes.push_back(d->Snapshot());
  stats_.drive = stats_.nodes.front();
  stats_.netft = box_->stats();
  stats_.can = bus_->stats();
  stats_.world_time_s = rig_.physics->time();
  stats_.world_drift_s =
      rig_.physics->started() ? stats_.world_time_s - Seconds(now - world_started_at_) : 0.0;
  stats_.log_lines = log_.lines();
}

RigEmulatorOutcome RigEmulator::Run() {
  origin_ = Clock::now();
  log_.set_origin(origin_);
  {
    EmulatorEventLog::Line line(log_, origin_, "emulator", "ready");
    line.Text("rig", rig_.name)
        .Text("can", options_.can)
        .Text("can_endpoint", can_endpoint())
        .Text("netft", netft_endpoint())
        .Unsigned("node", rig_.nodes.front().node_id);
    for (std::size_t i = 1; i < rig_.nodes.size(); ++i)
      line.Unsigned("node" + std::to_string(i + 1), rig_.nodes[i].node_id);
    line.Text("world_start", rig_.shared.world_start == WorldStart::kBoot ? "boot" : "enable")
        .Unsigned("faults", options_.faults.size());
  }
  timeline_.Arm(FaultTimeBase::kReady, origin_);
  if (rig_.shared.world_start == WorldStart::kBoot) {
    if (rig_.shared.world_start_delay_s == 0)
      StartWorld(origin_, "the emulator is ready (world.start = boot)");
    else
      world_start_at_ = origin_ + FromSeconds(rig_.shared.world_start_delay_s);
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
        for (const auto& d : drives_) d->AdvancePhysics(at);  // the joints held up to the start
        for (const auto& d : drives_) d->Poll(at);
        world_start_at_.reset();
        StartWorld(at, "world.start_delay after world.start");
      }
      timeline_.RunDue(now, [&](const EmulatorFaultTimeline::Action& a) { ApplyFault(a, now); });
      if (rig_.physics->started() && stats_.loop_passes > 0)
        stats_.longest_pass_gap_s = std::max(stats_.longest_pass_gap_s, Seconds(now - last_poll));
      for (const auto& d : drives_) d->AdvancePhysics(now);  // the world to now, every demand
      for (const auto& d : drives_) d->Poll(now);
      last_poll = now;
      if (!rig_.physics->status().ok()) {
        outcome.kind = RigEmulatorOutcome::Kind::kWorldFailed;
        outcome.message = rig_.physics->status().message;
        break;
      }
      box_->Service(now);
      LogBoxChanges(now);
      LogCanChanges(now);
      LogWorld(now);
      if (world_observer_ && rig_.physics->started()) world_observer_(*rig_.physics);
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
    devices::Epos2EmulatorSnapshot sum;  // over the nodes; every node counts each SYNC
    sum.syncs = stats_.drive.syncs;
    for (const devices::Epos2EmulatorSnapshot& n : stats_.nodes) {
      sum.rpdos += n.rpdos;
      sum.tpdos += n.tpdos;
      sum.sdo_requests += n.sdo_requests;
      sum.emcys_sent += n.emcys_sent;
    }
    line.Unsigned("syncs", sum.syncs)
        .Unsigned("rpdos", sum.rpdos)
        .Unsigned("tpdos", sum.tpdos)
        .Unsigned("sdo_requests", sum.sdo_requests)
        .Unsigned("emcys", sum.emcys_sent)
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
