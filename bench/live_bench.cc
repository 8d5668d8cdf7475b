// The live server's cost to the run: a 1 kHz tick loop (a small controller diagram ticked by an
// EventExecutor against the wall clock, as the real-time runner does) that publishes every tick's
// row on three channels and the run's time through a live::LiveSink, in four cases:
//   no_live       — no server at all (the reference),
//   no_client     — the server running, nobody connected,
//   client        — one client subscribed to every channel, reading,
//   client_stalled — that client plus one subscribed that never reads.
// Every tick publishes a row of 32 columns on five channels (about 1.4 kB of JSON).
// Each case runs kTicks ticks paced by sleep_until and reports, as counters, the p50/p99/max of
// the tick's own duration (tick + publish) and of its lateness (end of the tick's work after its
// scheduled instant), the ticks that missed their period, and the messages the queue and the
// stalled client dropped. Figures: docs/live.md ("What a live client costs the run").
#include <utility>
// (first: Boost 1.74's Asio needs <utility> in C++20)
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "live/foxglove_server.h"
#include "live/live_sink.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/event_executor.h"
#include "systems/primitives/adder.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/sine_source.h"
#include "systems/primitives/zero_order_hold.h"
#include "tests/live/ws_test_client.h"

namespace {

using namespace forcesync;
using Clock = std::chrono::steady_clock;
constexpr int kTicks = 5000;
constexpr double kPeriod = 1e-3;
constexpr int kColumns = 32;  // besides t

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1))];
}

void BM_LiveTickLoop(benchmark::State& state) {
  const int scenario = static_cast<int>(state.range(0));
  // The controller: two samplers of sines, an error, a gain.
  systems::DiagramBuilder b("controller");
  auto* r = b.AddSystem<primitives::SineSource<double>>("reference", 0.5, 2.0);
  auto* m = b.AddSystem<primitives::SineSource<double>>("measurement", 0.4, 2.1);
  auto* hr = b.AddSystem<primitives::ZeroOrderHold<double>>("sample_r", kPeriod);
  auto* hm = b.AddSystem<primitives::ZeroOrderHold<double>>("sample_m", kPeriod);
  auto* e = b.AddSystem<primitives::Adder<double>>("error", "+-");
  auto* k = b.AddSystem<primitives::Gain<double>>("gain", 4.0);
  b.Connect(r->get_output(), hr->get_input());
  b.Connect(m->get_output(), hm->get_input());
  b.Connect(hr->get_output(), e->get_input(0));
  b.Connect(hm->get_output(), e->get_input(1));
  b.Connect(e->get_output(), k->get_input());
  auto diagram = b.Build();
  auto context = diagram->CreateDefaultContext();
  systems::EventExecutor executor(context.get());

  std::unique_ptr<live::FoxgloveServer> server;
  std::unique_ptr<live::LiveSink> sink;
  std::vector<int> channels;
  if (scenario > 0) {
    live::FoxgloveServerOptions options;
    options.client_buffer_bytes = 1 << 20;  // 1 MiB: the stalled client fills it within the run
    server = std::make_unique<live::FoxgloveServer>(options);
    sink = std::make_unique<live::LiveSink>(server.get());
    // A trajectory as wide as the paper loop's (32 columns): three named groups and the whole
    // row in groups of 16 (LiveSink::AddAllColumns).
    std::vector<std::string> columns = {"t", "x_h", "x", "e", "u", "f", "f_filtered", "V", "bound"};
    for (int i = static_cast<int>(columns.size()); i <= kColumns; ++i)
      columns.push_back(std::string("c").append(std::to_string(i)));
    sink->SetColumns(columns);
    channels.push_back(sink->AddRowChannel("/trajectory/position", {"x_h", "x"}));
    channels.push_back(sink->AddRowChannel("/trajectory/command", {"e", "u"}));
    channels.push_back(sink->AddRowChannel("/trajectory/force", {"f", "f_filtered", "V", "bound"}));
    for (int id : sink->AddAllColumns("/all")) channels.push_back(id);
    server->Start();
  }
  std::string subscribe = R"({"op":"subscribe","subscriptions":[)";
  for (size_t i = 0; i < channels.size(); ++i)
    subscribe += (i ? "," : "") + std::string(R"({"id":)") + std::to_string(i + 1) +
                 R"(,"channelId":)" + std::to_string(channels[i]) + "}";
  subscribe += "]}";
  std::optional<live::test::WsTestClient> reader, stalled;
  std::atomic<bool> stop{false};
  std::thread reading;
  if (scenario >= 3) {
    stalled.emplace(server->port(), "foxglove.websocket.v1", 4096);
    stalled->SendText(subscribe);
  }
  if (scenario >= 2) {
    reader.emplace(server->port());
    reader->SendText(subscribe);
    reading = std::thread([&] {
      while (!stop.load()) reader->Read(std::chrono::milliseconds(100));
    });
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // subscriptions handled
  // LIVE_BENCH_FIFO=P: the tick loop at SCHED_FIFO priority P, as `hardware` runs it (the server's
  // and the clients' threads were made before and stay ordinary threads).
  if (const char* fifo = std::getenv("LIVE_BENCH_FIFO")) {
    sched_param p{};
    p.sched_priority = std::atoi(fifo);
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) != 0)
      state.SkipWithError("LIVE_BENCH_FIFO: SCHED_FIFO not permitted here");
  }

  std::vector<double> duration, lateness;
  duration.reserve(kTicks);
  lateness.reserve(kTicks);
  int missed = 0;
  for (auto _ : state) {
    const Clock::time_point start = Clock::now() + std::chrono::milliseconds(1);
    for (int i = 0; i < kTicks; ++i) {
      const Clock::time_point due = start + std::chrono::microseconds(1000 * i);
      std::this_thread::sleep_until(due);
      const Clock::time_point begin = Clock::now();
      const double t = i * kPeriod;
      executor.Tick(t);
      if (sink) {
        const double x = context->GetOutput(hm->get_output());
        const double u = context->GetOutput(k->get_output());
        double row[kColumns + 1] = {t,        context->GetOutput(hr->get_output()),
                                    x,        u / 4.0,
                                    u,        0.1 * u,
                                    0.05 * u, 0.5 * x * x,
                                    0.125};
        for (int c = 9; c <= kColumns; ++c) row[c] = u * c + x;
        sink->PublishRow(row);
      }
      const Clock::time_point end = Clock::now();
      duration.push_back(std::chrono::duration<double, std::micro>(end - begin).count());
      const double late = std::chrono::duration<double, std::micro>(end - due).count();
      lateness.push_back(late);
      missed += late > kPeriod * 1e6 ? 1 : 0;  // past the next tick's instant
    }
  }
  {
    sched_param p{};
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &p);
  }
  stop.store(true);
  if (reading.joinable()) reading.join();
  state.counters["duration_p50_us"] = Percentile(duration, 0.5);
  state.counters["duration_p99_us"] = Percentile(duration, 0.99);
  state.counters["duration_max_us"] = Percentile(duration, 1.0);
  state.counters["late_p99_us"] = Percentile(lateness, 0.99);
  state.counters["late_max_us"] = Percentile(lateness, 1.0);
  state.counters["missed"] = missed;
  if (server) {
    const live::LiveCounters c = server->counters();
    state.counters["dropped_queue"] = static_cast<double>(c.dropped_in_queue);
    // Connected in this order: the stalled client (case 3) first, then the reader.
    if (scenario == 3)
      state.counters["dropped_stalled"] = static_cast<double>(c.clients[0].dropped);
    if (scenario >= 2)
      state.counters["dropped_reader"] = static_cast<double>(c.clients.back().dropped);
    state.counters["sent"] = static_cast<double>(c.sent);
    server->Stop();
  }
}

BENCHMARK(BM_LiveTickLoop)
    ->ArgName("case")
    ->Arg(0)  // no_live
    ->Arg(1)  // no_client
    ->Arg(2)  // client
    ->Arg(3)  // client + stalled client
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
