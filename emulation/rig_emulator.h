#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "emulation/can_bus_fanout.h"
#include "emulation/devices/epos2_node_emulator.h"
#include "emulation/devices/netft_box_emulator.h"
#include "emulation/emulator_event_log.h"
#include "emulation/emulator_fault.h"
#include "emulation/emulator_fault_timeline.h"
#include "emulation/rig_emulator_config.h"
#include "emulation/rig_physics.h"
#include "emulation/sdo_abort_injector.h"
#include "hardware/can/can_transport.h"
#include "hardware/can/slcan_adapter_transport.h"

namespace forcesync::emulation {

/// What a RigEmulator is asked to play.
struct RigEmulatorOptions {
  /// The CAN side: "slcan:pty" (a new pseudo-terminal on which the emulator plays the USB-CAN
  /// adapter; the master opens "slcan:" + can_endpoint()), or any URI of
  /// hardware::can::OpenCanTransport through which the emulated node joins a bus:
  /// "cannelloni:127.0.0.1:PEER?local=PORT" (the tunnel: the master sends to PORT from PEER),
  /// "slcan:/dev/ttyACM0" (a real adapter, the emulator as its host), "socketcan:can0".
  std::string can = "slcan:pty";
  /// The Net F/T box's UDP endpoint "HOST:PORT": numeric IPv4, PORT 0..65535 (0: any free port,
  /// see netft_endpoint()); the real box listens on 49152.
  std::string netft = "127.0.0.1:49152";
  std::vector<EmulatorFault> faults;
  /// Run() returns after this long [s] (> 0), or at RequestStop(); nullopt: only at RequestStop().
  std::optional<double> duration_s;
};

/// A rig as a RigEmulator plays it: its world and the EPOS2 nodes on its one bus, node i driving
/// the world's joint(i) (nodes.size() == physics->joints(), 1..CanBusFanout::kMaxPorts, distinct
/// node ids), and the settings every rig shares (the box's and the world clock's).
struct EmulatedRig {
  std::string name;  ///< the rig's name, for the log ("wrist", "arm")
  std::unique_ptr<RigPhysics> physics;
  std::vector<devices::Epos2EmulatorConfig> nodes;
  EmulatorSharedConfig shared;
};

/// The wrist's EmulatedRig from its config (WristRigPhysics, the node epos2.node_id). Throws
/// config::UsageError for an invalid config.
EmulatedRig WristEmulatedRig(const RigEmulatorConfig& config);

/// How Run() ended.
struct RigEmulatorOutcome {
  enum class Kind {
    kStopped,          ///< RequestStop() (SIGINT/SIGTERM in the tool)
    kDurationReached,  ///< options.duration_s elapsed
    kWorldFailed,      ///< the simulated world could not be stepped (a NaN, the integrator)
    kDeviceFailed,     ///< a transport or socket broke (CanError, NetFtError)
  };
  Kind kind = Kind::kStopped;
  std::string message;  ///< why, for kWorldFailed and kDeviceFailed
  bool ok() const { return kind == Kind::kStopped || kind == Kind::kDurationReached; }
};

/// Counters of a run (Run() fills them; read them after it returns).
struct RigEmulatorStats {
  devices::Epos2EmulatorSnapshot drive;               ///< the first node emulator's, at the end
  std::vector<devices::Epos2EmulatorSnapshot> nodes;  ///< every node's, in the rig's order
  devices::NetFtBoxEmulator::Stats netft;
  hardware::can::CanTransportStats can;
  double world_time_s = 0.0;  ///< the world's clock at the end
  /// The world's clock minus the monotonic time since the world started, at the end [s]: how far
  /// the physics fell behind (−) or ran ahead (+) of the clock.
  double world_drift_s = 0.0;
  std::uint64_t loop_passes = 0;  ///< wake-ups of the poll loop
  /// The longest time between two passes of the loop while the world ran [s]: how long this
  /// process was held back (the loop wakes at least every 1 ms then), i.e. how late a setpoint
  /// or a SYNC could be taken up and the world stepped. What a comparison with `simulate` must
  /// allow for on the emulator's side.
  double longest_pass_gap_s = 0.0;
  std::uint64_t faults_applied = 0;
  std::uint64_t sdo_aborts_injected = 0;
  std::uint64_t log_lines = 0;
};

/// The robot's rig as its controller sees it: the rig's maxon EPOS2 nodes on one CAN bus
/// (devices::Epos2NodeEmulator each, behind a CanBusFanout port and its SdoAbortInjector) and one
/// ATI Net F/T box on UDP (devices::NetFtBoxEmulator) around the rig's simulated world and its
/// simulated human (a RigPhysics: WristRigPhysics, the world of `forcesync simulate --rig wrist`;
/// SimulatedArmPhysics, that of `--rig arm`), with faults injected at chosen times (per node, or
/// on every node) and every protocol event logged as one JSON line. What `forcesync emulate`
/// runs; docs/rig_emulator.md is its manual.
///
///   master ══ CAN ══▶ CanBusFanout ─▶ [SdoAbortInjector] ▶ Epos2NodeEmulator i ─ Step ─▶ joint(i)
///   master ══ UDP RDT ══▶ NetFtBoxEmulator ◀── SensorWrench() ◀── RigPhysics
///
/// One thread (Run()'s) does everything in one poll loop: it sleeps in ppoll() on the CAN
/// transport's fd, the box's socket and a wake-up eventfd until the earliest deadline — the node
/// emulators' (heartbeat, SDO timeout, the 1 ms physics step while a power stage is on), the
/// box's next record, the next fault, the world's log line, the end of the run, and at most 1 ms
/// while the world runs — and on every pass advances every node's joint to "now" (in steps of at
/// most 1 ms; RigPhysics), then polls every node (its frames and timers: a SYNC reads the world
/// at now), then the box (whose records carry the load of that instant). The world's clock is the
/// sum of those steps; it follows the monotonic clock to within the node emulator's rounding (<
/// 1e-12 s per pass), reported as world_drift_s and in the world's log lines.
///
/// The world starts (its t = 0, the hand at θ_h(0), the joint at rest at the start angle) when
/// a drive is first enabled (world.start = enable, the default) or when the emulator is ready
/// (boot), plus world.start_delay; until then the joint is held where it is. Faults are armed at
/// the emulator's time origin and at the first enable (EmulatorFault's time bases).
///
/// Nothing allocates per frame or per record while running; the log is written from the loop.
/// Thread-safety: RequestStop() from any thread or a signal handler; the rest from Run()'s thread.
class RigEmulator {
 public:
  using Clock = std::chrono::steady_clock;

  /// Opens the devices and builds `rig`'s world (a rig's: WristEmulatedRig, ArmEmulatedRig).
  /// Throws config::UsageError, one line, for anything that stops it from starting: a bad URI or
  /// endpoint, a device that cannot be opened, a UDP port in use, a fault for a node that is not
  /// on the bus. `log` must outlive the emulator; its origin is set by Run().
  RigEmulator(const RigEmulatorOptions& options, EmulatedRig rig, EmulatorEventLog& log);
  /// The same on a CAN transport the caller opened (tests, programs with their own bus).
  RigEmulator(const RigEmulatorOptions& options, EmulatedRig rig,
              std::unique_ptr<hardware::can::CanTransport> bus, EmulatorEventLog& log);
  ~RigEmulator();
  RigEmulator(const RigEmulator&) = delete;
  RigEmulator& operator=(const RigEmulator&) = delete;

  /// Where a master connects to the CAN side: the pty's slave path for "slcan:pty"
  /// ("/dev/pts/5"), "127.0.0.1:PORT" (the local port) for cannelloni, else the URI.
  std::string can_endpoint() const;
  /// The box's "HOST:PORT" (the port actually bound).
  std::string netft_endpoint() const;
  bool plays_slcan_adapter() const { return adapter_ != nullptr; }

  /// Runs the rig until RequestStop(), the duration, or a failure; logs "ready" first and "stop"
  /// last. Call once.
  RigEmulatorOutcome Run();
  /// Ends Run() soon (async-signal-safe: an atomic store and a write(2) to an eventfd).
  void RequestStop();

  /// Called on Run()'s thread on every pass of its loop once the world has started, after the
  /// physics was advanced to now: what a live view of the emulated world publishes
  /// (study::ServeEmulatorLive, from RigPhysics's live fields). Must not block or allocate. Set it
  /// before Run().
  using WorldObserver = std::function<void(const RigPhysics& physics)>;
  void SetWorldObserver(WorldObserver observer) { world_observer_ = std::move(observer); }

  const RigEmulatorStats& stats() const { return stats_; }
  const RigEmulatorOptions& options() const { return options_; }
  const RigPhysics& physics() const { return *rig_.physics; }
  const EmulatedRig& rig() const { return rig_; }
  /// The node ids on the bus, in the rig's order.
  std::vector<std::uint8_t> node_ids() const;

 private:
  void Setup(std::unique_ptr<hardware::can::CanTransport> bus);
  void CheckFaultNodes() const;
  /// Calls act(node index) for the fault's node, or every node.
  template <class Act>
  void ForFaultNodes(const EmulatorFault& fault, Act act);
  void OnDriveEvent(const devices::Epos2EmulatorEvent& e);
  void StartWorld(Clock::time_point at, const char* why);
  void ApplyFault(const EmulatorFaultTimeline::Action& action, Clock::time_point now);
  void LogBoxChanges(Clock::time_point now);
  void LogCanChanges(Clock::time_point now);
  void LogWorld(Clock::time_point now);
  void FillStats(Clock::time_point now);
  Clock::time_point Deadline(Clock::time_point now) const;

  RigEmulatorOptions options_;
  EmulatorEventLog& log_;
  std::unique_ptr<hardware::can::CanTransport> bus_;
  hardware::can::SlcanAdapterTransport* adapter_ = nullptr;  // bus_ when "slcan:pty"
  EmulatedRig rig_;
  std::unique_ptr<CanBusFanout> fanout_;
  std::vector<std::unique_ptr<SdoAbortInjector>> injectors_;
  std::vector<std::unique_ptr<devices::Epos2NodeEmulator>> drives_;
  std::unique_ptr<devices::NetFtBoxEmulator> box_;
  EmulatorFaultTimeline timeline_;
  devices::NetFtBoxEmulator::Faults box_faults_;
  int wake_fd_ = -1;
  std::atomic<bool> stop_{false};

  // The run's clock.
  Clock::time_point origin_{};
  std::optional<Clock::time_point> enabled_at_;      // first Operation enabled (any node)
  std::optional<Clock::time_point> world_start_at_;  // due, not yet started
  Clock::time_point world_started_at_{};
  Clock::time_point next_world_log_ = Clock::time_point::max();
  double last_sync_world_time_ = -1.0;  // world time of the last SYNC (its phase on the grid)
  // What was last logged, to log changes.
  devices::NetFtBoxEmulator::Stats last_box_{};
  hardware::can::CanTransportStats last_can_{};
  bool last_channel_open_ = false;
  std::uint32_t last_bitrate_ = 0;
  RigEmulatorStats stats_;
  WorldObserver world_observer_;
};

}  // namespace forcesync::emulation
