// live_loop: a small sampled-data loop served live, the program the node and Chromium tests
// (tests/live/*.mjs) run. It is also the shortest complete use of the live API: a diagram, a
// Simulator, a Logger attached to a live::LiveSink, free-form channels for a monitor and a
// supervisor state, and a systems::ParameterTuner shared by --set-at and the live server.
//
//   r(t) = A sin(ω t) ──▶(+)──e──▶ ZeroOrderHold (1 ms) ──▶ Gain k ──u──▶ FirstOrderFilter τ ──▶ y
//                         ▲− ────────────────────────────────────────────────────────────────┘
//
// Usage: live_loop [--live [HOST:]PORT] [--duration T] [--speed S] [--wait-clients N]
//                  [--csv PATH] [--changes PATH] [--set-at T:NAME=VALUE]... [--no-tune]
//                  [--linger SECONDS]
// --speed S: run at S × real time (0: as fast as possible). Prints "live_loop: port N" when the
// server listens, then the server's start message; at the end the counters as one JSON line.
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "live/foxglove_server.h"
#include "live/live_sink.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/parameter_tuner.h"
#include "systems/primitives/adder.h"
#include "systems/primitives/first_order_filter.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/sine_source.h"
#include "systems/primitives/zero_order_hold.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulator.h"

namespace {

using namespace forcesync;

double ToDouble(const std::string& s, const std::string& what) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size())
    throw std::invalid_argument(what + ": '" + s + "' is not a number");
  return v;
}

int Run(int argc, char** argv) {
  std::string csv, changes_path;
  live::FoxgloveServerOptions options;
  int wait_clients = 0;
  double duration = 3.0, speed = 1.0, linger = 0.0;
  bool tune = true;
  std::vector<std::string> set_at;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--live")
      live::ParseLiveAddress(next(), &options);
    else if (a == "--duration")
      duration = ToDouble(next(), a);
    else if (a == "--speed")
      speed = ToDouble(next(), a);
    else if (a == "--wait-clients")
      wait_clients = static_cast<int>(ToDouble(next(), a));
    else if (a == "--csv")
      csv = next();
    else if (a == "--changes")
      changes_path = next();
    else if (a == "--set-at")
      set_at.push_back(next());
    else if (a == "--no-tune")
      tune = false;
    else if (a == "--linger")
      linger = ToDouble(next(), a);
    else
      throw std::invalid_argument("unknown argument '" + a + "'");
  }
  constexpr double kTick = 1e-3;

  systems::DiagramBuilder builder("loop");
  auto* reference = builder.AddSystem<primitives::SineSource<double>>("reference", 0.5, 2.0);
  auto* error = builder.AddSystem<primitives::Adder<double>>("error", "+-");
  auto* sample = builder.AddSystem<primitives::ZeroOrderHold<double>>("sample", kTick);
  auto* gain = builder.AddSystem<primitives::Gain<double>>("gain", 4.0);
  auto* plant = builder.AddSystem<primitives::FirstOrderFilter<double>>("plant", 0.2);
  builder.Connect(reference->get_output(), error->get_input(0));
  builder.Connect(plant->get_output(), error->get_input(1));
  builder.Connect(error->get_output(), sample->get_input());
  builder.Connect(sample->get_output(), gain->get_input());
  builder.Connect(gain->get_output(), plant->get_input());
  auto diagram = builder.Build();

  systems::SimulatorConfig config;
  config.integrator = systems::IntegratorKind::kRk4;
  config.settings.fixed_step = 2.5e-4;
  systems::Simulator sim(*diagram, config);
  systems::ParameterTuner tuner(&sim.context(), kTick);
  if (!tune) tuner.DisableSetting("this run was started with --no-tune");
  for (const std::string& s : set_at) tuner.ScheduleText(s);
  sim.SetParameterTuner(&tuner);

  systems::Logger logger(2e-3);
  logger.AddPort(reference->get_output(), "x_h");
  logger.AddPort(plant->get_output(), "x");
  logger.AddPort(sample->get_output(), "e");
  logger.AddPort(gain->get_output(), "u");
  sim.AddLogger(&logger);

  options.name = "forcesync live_loop";
  options.tuner = &tuner;
  live::FoxgloveServer server(options);
  live::LiveSink sink(&server);
  sink.AttachTo(&logger);
  sink.AddRowChannel("/trajectory/position", {"x", "x_h"}, {"m", "m"});
  sink.AddRowChannel("/trajectory/command", {"u"}, {"N"});
  sink.AddRowChannel("/trajectory/error", {"e"}, {"m"});
  sink.SetFinalTime(duration);
  const int lyapunov = sink.AddChannel("/monitor/lyapunov", "forcesync.Lyapunov",
                                       {{"V", live::LiveField::Kind::kNumber, "m^2"},
                                        {"bound", live::LiveField::Kind::kNumber, "m^2"}},
                                       0.01);
  const int supervisor = sink.AddChannel("/supervisor/state", "forcesync.SupervisorState",
                                         {{"code", live::LiveField::Kind::kNumber, ""},
                                          {"state", live::LiveField::Kind::kText, ""},
                                          {"fault", live::LiveField::Kind::kText, ""}},
                                         0.1);
  sim.AddMonitor([&](const systems::Context& c) {
    const double e = c.GetOutput(sample->get_output());
    const double v[2] = {0.5 * e * e, 0.125};
    sink.Publish(lyapunov, c.time(), v);
    const double code = 1.0;
    const std::string_view texts[2] = {"running", "none"};
    sink.Publish(supervisor, c.time(), std::span<const double>(&code, 1), texts);
    return systems::MonitorDecision::Continue();
  });

  server.Start();
  std::cout << "live_loop: port " << server.port() << "\n" << server.StartMessage() << std::endl;
  const auto wait_until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (server.num_clients() < wait_clients && std::chrono::steady_clock::now() < wait_until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  // Let a client that just connected subscribe before the first rows.
  if (wait_clients > 0) std::this_thread::sleep_for(std::chrono::milliseconds(300));

  const auto start = std::chrono::steady_clock::now();
  systems::SimulationStatus status;
  for (double t = 0.0; t < duration;) {
    t = std::min(duration, t + 0.01);
    status = sim.AdvanceTo(t);
    if (!status.ok()) break;
    if (speed > 0.0)
      std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                std::chrono::duration<double>(t / speed)));
  }
  {
    const double code = 0.0;
    const std::string_view texts[2] = {"finished", "none"};
    server.Publish(supervisor, sim.context().time(), std::span<const double>(&code, 1), texts);
  }
  if (!csv.empty()) logger.WriteCsv(csv);
  if (!changes_path.empty()) {
    std::ofstream out(changes_path);
    out << "time,name,old,new\n";
    char buffer[4][32];
    for (const systems::ParameterChange& ch : tuner.changes()) {
      const double v[3] = {ch.time, ch.old_value, ch.new_value};
      std::string f[3];
      for (int k = 0; k < 3; ++k) {
        const auto r = std::to_chars(buffer[k], buffer[k] + 32, v[k]);
        f[k] = std::string(buffer[k], r.ptr);
      }
      out << f[0] << "," << ch.name << "," << f[1] << "," << f[2] << "\n";
    }
  }
  if (linger > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(linger));
  // Let the server send what is queued before it closes.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const live::LiveCounters c = server.counters();
  server.Stop();
  std::cout << "{\"published\":" << c.published << ",\"dropped_in_queue\":" << c.dropped_in_queue
            << ",\"sent\":" << c.sent << ",\"clients\":" << c.clients_total << ",\"outcome\":\""
            << (status.ok() ? "ok" : status.message) << "\"}" << std::endl;
  return status.ok() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "live_loop: " << e.what() << "\n";
    return 2;
  }
}
