#include "apps/forcesync/emulate_command.h"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/forcesync/cli_common.h"
#include "config/value_text.h"
#include "emulation/emulator_event_log.h"
#include "emulation/emulator_fault.h"
#include "emulation/rig_emulator.h"
#include "emulation/rig_emulator_config.h"
#include "study/emulator_live.h"
#include "study/rig_definition.h"
#include "study/rig_emulation.h"
#include "study/usage_error.h"

namespace forcesync::cli {
namespace {

struct EmulateOptions {
  std::string rig = "wrist";
  std::string can;
  std::string netft = "127.0.0.1:49152";
  std::string node_id;
  std::string config_file;
  std::vector<std::string> sets;
  std::vector<std::string> faults;
  std::string log_file;
  std::string duration;
  bool list_keys = false;
  bool quiet = false;
  study::LiveRequest live;  ///< --live, --live-allow-non-loopback
};

emulation::RigEmulator* g_emulator = nullptr;

extern "C" void OnEmulatorStopSignal(int) {
  if (g_emulator) g_emulator->RequestStop();
}

void PrintKeys(const study::RigEmulation& emulation, const std::string& rig) {
  std::cout << "The emulator's keys:\n";
  for (const auto& k : emulation.EmulatorKeys())
    std::printf("  %-26s %-12s %s\n", k.key.c_str(), k.value.c_str(), k.help.c_str());
  std::cout << "The simulated world's keys (those of 'forcesync simulate --rig " << rig
            << "'; the controller's are accepted and not used):\n";
  std::fflush(stdout);
  for (const auto& k : emulation.WorldKeys())
    std::printf("  %-26s %-12s %s\n", k.key.c_str(), k.value.c_str(), k.help.c_str());
  std::fflush(stdout);
}

int RunEmulate(const EmulateOptions& o) {
  const study::RigEmulation* emulation = nullptr;
  try {
    const study::RigDefinition& rig = study::RigRegistry::Global().Get(o.rig);
    emulation = rig.emulation();
    if (emulation == nullptr)
      throw study::UsageError("--rig '" + o.rig +
                              "': this rig has no emulator (its registration declares none)");
  } catch (const study::UsageError& e) {
    PrintError(std::string("emulate: ") + e.what());
    return kExitUsage;
  }
  if (o.list_keys) {
    PrintKeys(*emulation, o.rig);
    return kExitOk;
  }
  study::EmulationRequest request;
  std::FILE* log_stream = stderr;
  std::FILE* log_file = nullptr;
  try {
    if (o.can.empty())
      throw study::UsageError(
          "--can is required: slcan:pty (a pseudo-terminal the master opens as an slcan "
          "adapter), cannelloni:HOST:PORT?local=PORT, slcan:DEVICE or socketcan:IFACE");
    request.config.config_file = o.config_file;
    if (!o.node_id.empty())
      request.config.flags.push_back({"--node-id", "epos2.node_id", o.node_id});
    request.config.sets = o.sets;
    request.can = o.can;
    request.netft = o.netft;
    request.faults = o.faults;
    if (!o.duration.empty()) {
      double d = 0;
      try {
        d = config::ParseNumber("--duration", o.duration);
      } catch (const std::invalid_argument&) {
        d = 0;
      }
      if (!(d > 0) || !std::isfinite(d))
        throw study::UsageError("--duration '" + o.duration +
                                "': expected a number of seconds > 0");
      request.duration_s = d;
    }
    study::CheckLiveRequest(o.live);
    if (!o.log_file.empty()) {
      log_file = std::fopen(o.log_file.c_str(), "w");
      if (!log_file)
        throw study::UsageError("--log '" + o.log_file +
                                "': cannot write it: " + std::strerror(errno));
      log_stream = log_file;
    }
  } catch (const study::UsageError& e) {
    PrintError(std::string("emulate: ") + e.what());
    return kExitUsage;
  }
  // The log is written a line at a time from the loop and flushed once per pass.
  std::setvbuf(log_stream, nullptr, _IOFBF, 1 << 16);
  struct Closer {
    std::FILE* f;
    ~Closer() {
      if (f) std::fclose(f);
    }
  } closer{log_file};

  emulation::EmulatorEventLog log(log_stream, std::chrono::steady_clock::now());
  std::unique_ptr<emulation::RigEmulator> emulator;
  try {
    emulator = emulation->Start(request, log);
  } catch (const study::UsageError& e) {
    PrintError(std::string("emulate: ") + e.what());
    return kExitUsage;
  }

  std::unique_ptr<study::LiveRun> live;
  try {
    live = study::ServeEmulatorLive(o.live, *emulator, PrintLive);
  } catch (const std::exception& e) {
    PrintError(std::string("emulate: ") + e.what());
    return kExitRunFailed;
  }

  // SIGINT/SIGTERM end the run cleanly; a closed log pipe must not kill the emulator.
  g_emulator = emulator.get();
  struct sigaction action {};
  action.sa_handler = &OnEmulatorStopSignal;
  sigemptyset(&action.sa_mask);
  struct sigaction old_int {
  }, old_term{};
  sigaction(SIGINT, &action, &old_int);
  sigaction(SIGTERM, &action, &old_term);
  std::signal(SIGPIPE, SIG_IGN);

  // The contract with whoever started us (scripts, tests): the endpoints, then "ready".
  if (emulator->plays_slcan_adapter())
    std::printf("slcan: %s\n", emulator->can_endpoint().c_str());
  else if (request.can.rfind("cannelloni:", 0) == 0)
    std::printf("cannelloni: %s\n", emulator->can_endpoint().c_str());
  else
    std::printf("can: %s\n", emulator->can_endpoint().c_str());
  std::printf("netft: %s\nready\n", emulator->netft_endpoint().c_str());
  std::fflush(stdout);
  if (!o.quiet) {
    std::string nodes;
    for (const std::uint8_t id : emulator->node_ids())
      nodes += (nodes.empty() ? "" : ", ") + std::to_string(id);
    std::fprintf(
        stderr,
        "forcesync: emulate: EPOS2 node%s %s on %s, Net F/T on %s; world starts on %s; "
        "%zu fault(s); Ctrl-C to stop\n",
        emulator->node_ids().size() > 1 ? "s" : "", nodes.c_str(), emulator->can_endpoint().c_str(),
        emulator->netft_endpoint().c_str(),
        emulator->rig().shared.world_start == emulation::WorldStart::kBoot ? "boot" : "enable",
        emulator->options().faults.size());
    std::fflush(stderr);
  }

  const emulation::RigEmulatorOutcome outcome = emulator->Run();
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  g_emulator = nullptr;
  const study::LiveOutcome live_outcome = live->Finish();
  const emulation::RigEmulatorStats& s = emulator->stats();
  if (!outcome.ok()) {
    PrintError(std::string("emulate: ") + outcome.message);
    return kExitRunFailed;
  }
  if (!o.quiet) {
    std::fprintf(stderr,
                 "forcesync: emulate: stopped (%s): %llu SYNCs, %llu RPDOs, %llu TPDOs, %llu "
                 "SDO requests, %llu EMCYs; %llu RDT records; world t = %.3f s, drift %.3g us\n",
                 outcome.kind == emulation::RigEmulatorOutcome::Kind::kDurationReached
                     ? "duration reached"
                     : "signal",
                 static_cast<unsigned long long>(s.drive.syncs),
                 static_cast<unsigned long long>(s.drive.rpdos),
                 static_cast<unsigned long long>(s.drive.tpdos),
                 static_cast<unsigned long long>(s.drive.sdo_requests),
                 static_cast<unsigned long long>(s.drive.emcys_sent),
                 static_cast<unsigned long long>(s.netft.records_sent), s.world_time_s,
                 1e6 * s.world_drift_s);
    if (live_outcome.counters)
      std::fprintf(stderr,
                   "forcesync: emulate: live: %lld messages published, %lld dropped in the "
                   "queue, %lld sent to %lld client(s)\n",
                   static_cast<long long>(live_outcome.counters->published),
                   static_cast<long long>(live_outcome.counters->dropped_in_queue),
                   static_cast<long long>(live_outcome.counters->sent),
                   static_cast<long long>(live_outcome.counters->clients_total));
    std::fflush(stderr);
  }
  return kExitOk;
}

}  // namespace

Command AddEmulateCommand(CLI::App& app) {
  auto o = std::make_shared<EmulateOptions>();
  Command c;
  CLI::App* e = c.app = app.add_subcommand(
      "emulate",
      "Play the robot's rig for a controller: its EPOS2 drives on one CAN bus and an ATI Net F/T "
      "box on UDP around the rig's simulated world and its simulated human (docs/rig_emulator.md)");
  e->add_option("--rig", o->rig,
                RigFlagHelp() + " (default here: wrist; wrist and arm have an emulator)")
      ->type_name("NAME");
  e->add_option("--can", o->can,
                "slcan:pty (play the USB-CAN adapter on a new pseudo-terminal; its path is "
                "printed) | cannelloni:HOST:PEER?local=PORT | slcan:DEVICE | socketcan:IFACE; "
                "required")
      ->type_name("URI");
  e->add_option("--netft", o->netft,
                "The Net F/T box's UDP endpoint (numeric IPv4; port 0: any free one, printed); "
                "default 127.0.0.1:49152")
      ->type_name("HOST:PORT");
  e->add_option("--node-id", o->node_id,
                "The wrist's EPOS2 node id, 1..127 (key epos2.node_id; the arm's: joint1.node_id, "
                "joint2.node_id)")
      ->type_name("N");
  e->add_option("--config", o->config_file,
                "YAML file of config keys: the rig's (as 'simulate --rig NAME') and the "
                "emulator's (--list-keys)")
      ->type_name("FILE.yaml");
  e->add_option("--set", o->sets, "Set one config key (see --list-keys); repeatable; wins")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  e->add_option("--fault", o->faults,
                "Inject a fault at a time: KIND@T[:ARGS], T = seconds after ready or "
                "enable+SECONDS; kinds heartbeat-stop, emcy, sdo-silence, sdo-abort, rdt-drop, "
                "rdt-reorder, sensor-stall, sensor-saturate, can-latency, rdt-latency; the EPOS2's "
                "take a last :node=N (default: every node); repeatable")
      ->type_name("SPEC")
      ->allow_extra_args(false);
  e->add_option("--log", o->log_file, "Write the JSON-lines event log here (default: stderr)")
      ->type_name("FILE");
  e->add_option("--duration", o->duration,
                "Stop after this many seconds (default: at SIGINT/SIGTERM)")
      ->type_name("S");
  AddLiveFlags(e, &o->live, LiveFlagSet::kEmulate);
  e->add_flag("--list-keys", o->list_keys, "Print every config key with its default, and exit");
  e->add_flag("-q,--quiet", o->quiet, "No information lines on stderr (errors still)");
  e->footer(
      "stdout: 'slcan: PATH' | 'cannelloni: HOST:PORT' | 'can: URI', then 'netft: HOST:PORT', "
      "then 'ready'. Config precedence: defaults < --config < --node-id < --set.");
  c.run = [o](const std::vector<std::string>&) { return RunEmulate(*o); };
  return c;
}

}  // namespace forcesync::cli
