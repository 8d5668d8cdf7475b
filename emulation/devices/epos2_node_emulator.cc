#include "emulation/devices/epos2_node_emulator.h"

#include <poll.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "hardware/canopen/cob_id.h"
#include "hardware/epos2/epos2_error_codes.h"
#include "hardware/epos2/epos2_objects.h"

namespace forcesync::emulation::devices {

using canopen::NmtState;
using canopen::ObjectEntry;
namespace object = epos2::object;
namespace epos2_error = epos2::epos2_error;

namespace {
const Epos2EmulatorConfig& Checked(const Epos2EmulatorConfig& config) {
  if (!canopen::IsValidNodeId(config.node_id))
    throw std::invalid_argument("Epos2NodeEmulator: node id " + std::to_string(config.node_id) +
                                " is not allowed; it must be in 1 .. 127");
  return config;
}
}  // namespace

Epos2NodeEmulator::Epos2NodeEmulator(can::CanTransport& bus, const Epos2EmulatorConfig& config,
                                     DrivePhysics& physics, Log log)
    : bus_(bus),
      physics_(physics),
      link_(bus, Checked(config).node_id, std::move(log)),
      sdo_(link_, config),
      emcy_(link_, sdo_.dictionary()),
      heartbeats_(link_, sdo_.dictionary()),
      pdos_(link_, sdo_.dictionary(),
            [this](Clock::time_point now, const std::string& why) {
              cia402_.EnterFault(epos2_error::kCanPdoLength, now, why);
            }),
      cia402_(link_, sdo_.dictionary(), config.units, physics, emcy_),
      nmt_(link_) {
  cia402_.set_on_fault_reset([this] { heartbeats_.ClearLoss(); });
  canopen::ObjectDictionary& od = sdo_.dictionary();
  od.set_write_hook([this](const ObjectEntry& e, std::int64_t v) { return CheckWrite(e, v); });
  od.set_written_hook([this](const ObjectEntry& e) { OnWritten(e); });
}

Epos2NodeEmulator::~Epos2NodeEmulator() = default;

// ------------------------------------------------------------------------------ the dictionary

std::uint32_t Epos2NodeEmulator::CheckWrite(const ObjectEntry& e, std::int64_t v) const {
  if (EmulatedPdos::IsParameter(e.address)) return pdos_.CheckWrite(e, v, nmt_.state());
  return sdo_.CheckValue(e, v);
}

void Epos2NodeEmulator::OnWritten(const ObjectEntry& e) {
  if (EmulatedPdos::IsParameter(e.address)) {
    pdos_.Resolve();
  } else if (e.address == object::kControlword) {
    cia402_.OnControlword(static_cast<std::uint16_t>(e.value), now_);
  } else if (e.address == object::kModesOfOperation) {
    cia402_.OnModeWritten(e.value, now_);
  } else if (e.address == object::kConsumerHeartbeatTime) {
    heartbeats_.Configure();
  } else if (e.address == object::kProducerHeartbeatTime) {
    heartbeats_.ProducerTimeWritten(now_);
  } else if (e.address == object::kErrorHistoryCount) {
    emcy_.ClearHistory();
  } else if (e.address == object::kPositionModeSetting ||
             e.address == object::kVelocityModeSetting ||
             e.address == object::kCurrentModeSetting) {
    cia402_.OnSetpointWritten();
  }
}

// ------------------------------------------------------------------------------ frames

void Epos2NodeEmulator::PowerOnLocked(Clock::time_point now) {
  nmt_.Boot(now);
  heartbeats_.Restart(now);
  cia402_.PowerOn(now);
}

void Epos2NodeEmulator::PowerOn(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  if (!nmt_.booted()) PowerOnLocked(now);
}

void Epos2NodeEmulator::Reset(EmulatedNmt::Reset reset, Clock::time_point now) {
  canopen::ObjectDictionary& od = sdo_.dictionary();
  if (reset == EmulatedNmt::Reset::kNode) {
    od.ResetToDefaults(0x0000, 0xFFFF);
    cia402_.ResetApplication();
  } else {
    od.ResetToDefaults(0x1000, 0x1FFF);
  }
  pdos_.Resolve();
  heartbeats_.Configure();
  sdo_.Reset();
  link_.DropHeld();
  PowerOnLocked(now);
}

void Epos2NodeEmulator::HandleSync(Clock::time_point now) {
  if (!nmt_.operational()) return;
  pdos_.OnSync(now);
  cia402_.UpdateActuals();  // the TPDOs carry the values of this instant
  pdos_.TransmitSynchronous(now);
}

void Epos2NodeEmulator::HandleFrame(const can::CanFrame& f, Clock::time_point now) {
  if (f.error || f.extended) return;
  if (EmulatedNmt::IsNmtFrame(f)) {
    if (const EmulatedNmt::Reset r = nmt_.Command(f, now); r != EmulatedNmt::Reset::kNone)
      Reset(r, now);
    return;
  }
  if (f.id == (static_cast<std::uint32_t>(sdo_.dictionary().Get(object::kCobIdSync)) & 0x7FF) &&
      !f.rtr) {
    HandleSync(now);
    return;
  }
  if (sdo_.IsRequest(f)) {
    sdo_.HandleRequest(f, now, nmt_.state());
    return;
  }
  if (heartbeats_.HandleFrame(f, now)) return;
  if (!nmt_.operational() || f.rtr) return;
  pdos_.HandleRpdo(f, now);
}

void Epos2NodeEmulator::AdvancePhysics(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  now_ = now;
  if (!nmt_.booted()) PowerOnLocked(now);
  cia402_.Advance(now);
}

void Epos2NodeEmulator::Poll(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  now_ = now;
  if (!nmt_.booted()) PowerOnLocked(now);
  cia402_.Advance(now);
  if (injected_fault_ && now >= injected_fault_->second) {
    const std::uint16_t code = injected_fault_->first;
    injected_fault_.reset();
    cia402_.EnterFault(code, now, "injected by the fault knob");
  }
  can::CanFrame f;
  while (bus_.Receive(&f, std::chrono::microseconds(0))) HandleFrame(f, now);
  std::string why;
  if (heartbeats_.PollConsumer(now, &why)) cia402_.EnterFault(epos2_error::kCanLifeGuard, now, why);
  heartbeats_.PollProducer(now, nmt_.state());
  sdo_.Poll(now);
  if (nmt_.operational()) pdos_.TransmitOnChange(now);
  link_.SendDue(now);
  bus_.Flush();
}

Epos2NodeEmulator::Clock::time_point Epos2NodeEmulator::NextDeadline() const {
  std::lock_guard lock(mutex_);
  if (!nmt_.booted()) return Clock::now();
  Clock::time_point t =
      std::min({heartbeats_.deadline(), sdo_.deadline(), link_.next_due(), cia402_.next_step()});
  if (injected_fault_) t = std::min(t, injected_fault_->second);
  return t;
}

void Epos2NodeEmulator::Run(std::stop_token stop) {
  while (!stop.stop_requested()) {
    const Clock::time_point now = Clock::now();
    Poll(now);
    const Clock::time_point until = std::min(NextDeadline(), now + std::chrono::milliseconds(10));
    const auto wait = std::chrono::duration_cast<std::chrono::nanoseconds>(until - Clock::now());
    if (wait.count() <= 0) continue;
    timespec ts{static_cast<time_t>(wait.count() / 1000000000LL),
                static_cast<long>(wait.count() % 1000000000LL)};
    pollfd p{bus_.fd(), POLLIN, 0};
    ::ppoll(&p, 1, &ts, nullptr);
  }
}

// ------------------------------------------------------------------------------ knobs

void Epos2NodeEmulator::StopHeartbeat(Clock::time_point at) {
  std::lock_guard lock(mutex_);
  heartbeats_.StopAt(at);
}

void Epos2NodeEmulator::ResumeHeartbeat() {
  std::lock_guard lock(mutex_);
  heartbeats_.Resume(Clock::now());
}

void Epos2NodeEmulator::InjectFault(std::uint16_t error_code, Clock::time_point at) {
  std::lock_guard lock(mutex_);
  injected_fault_ = std::make_pair(error_code, at);
  link_.Record(Clock::now(), "knob", {}, 0, error_code, "fault will be injected");
}

void Epos2NodeEmulator::SetSdoSilent(bool silent) {
  std::lock_guard lock(mutex_);
  sdo_.SetSilent(silent);
  link_.Record(Clock::now(), "knob", {}, silent, 0, silent ? "SDO silence on" : "SDO silence off");
}

void Epos2NodeEmulator::SetResponseLatency(Clock::duration latency) {
  std::lock_guard lock(mutex_);
  link_.SetResponseLatency(latency);
  link_.Record(Clock::now(), "knob", {},
               std::chrono::duration_cast<std::chrono::microseconds>(latency).count(), 0,
               "response latency [us]");
}

Epos2EmulatorSnapshot Epos2NodeEmulator::Snapshot() const {
  std::lock_guard lock(mutex_);
  Epos2EmulatorSnapshot s;
  s.powered = nmt_.booted();
  s.nmt_state = nmt_.state();
  s.state = cia402_.state();
  s.statusword = cia402_.statusword();
  s.controlword = cia402_.controlword();
  s.mode = cia402_.mode();
  s.demand = cia402_.demand();
  s.measurement = physics_.Measure();
  s.last_error_code = emcy_.last_error_code();
  s.faults = cia402_.faults();
  s.syncs = pdos_.syncs();
  s.rpdos = pdos_.rpdos_received();
  s.tpdos = pdos_.tpdos_sent();
  s.sdo_requests = sdo_.requests();
  s.sdo_ignored = sdo_.ignored();
  s.heartbeats_sent = heartbeats_.heartbeats_sent();
  s.emcys_sent = emcy_.emcys_sent();
  s.heartbeat_stopped = heartbeats_.stopped();
  s.master_heartbeat_lost = heartbeats_.master_lost();
  return s;
}

std::int64_t Epos2NodeEmulator::ObjectValue(canopen::ObjectAddress address) const {
  std::lock_guard lock(mutex_);
  return sdo_.dictionary().Get(address);
}

}  // namespace forcesync::emulation::devices
