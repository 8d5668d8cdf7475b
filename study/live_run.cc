#include "study/live_run.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "study/rig_definition.h"
#include "study/sweep_row.h"
#include "study/usage_error.h"
#include "systems/framework/framework_error.h"

namespace forcesync::study {
namespace {

constexpr int kColumnsPerChannel = 16;

}  // namespace

live::FoxgloveServerOptions CheckLiveRequest(const LiveRequest& request) {
  live::FoxgloveServerOptions options;
  if (!std::isfinite(request.speed) || request.speed < 0)
    throw UsageError("--live-speed " + NumberText(request.speed) +
                     ": expected a number >= 0 (1: real time, 0: as fast as possible)");
  if (request.wait_clients < 0 || request.wait_clients > LiveRequest::kMaxWaitClients)
    throw UsageError("--live-wait " + std::to_string(request.wait_clients) +
                     ": expected a number of clients in [0, " +
                     std::to_string(LiveRequest::kMaxWaitClients) + "]");
  if (!request.serving()) {
    if (request.wait_clients > 0) throw UsageError("--live-wait needs --live [HOST:]PORT");
    if (request.allow_non_loopback)
      throw UsageError("--live-allow-non-loopback needs --live [HOST:]PORT");
    return options;
  }
  try {
    live::ParseLiveAddress(request.address, &options);
    options.allow_non_loopback = request.allow_non_loopback;
    live::ValidateFoxgloveServerOptions(options);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    throw UsageError(what.rfind("--live", 0) == 0 ? what
                                                  : "--live " + request.address + ": " + what);
  }
  return options;
}

void CheckSetAt(const std::vector<std::string>& set_at, systems::Context* context,
                double tick_period, double duration) {
  if (set_at.empty()) return;
  systems::ParameterTuner tuner(context, tick_period);
  for (const std::string& text : set_at) {
    const size_t colon = text.find(':'), eq = text.rfind('=');
    if (colon != std::string::npos && eq != std::string::npos && eq > colon + 1) {
      const std::string name = text.substr(colon + 1, eq - colon - 1);
      if (tuner.IndexOf(name) < 0) {
        std::string known;
        for (const systems::ParameterInfo& p : tuner.parameters())
          known += (known.empty() ? "" : ", ") + p.name;
        throw UsageError("--set-at '" + text + "': the run has no parameter '" + name +
                         "'; its parameters are: " + known);
      }
    }
    try {
      tuner.ScheduleText(text);
    } catch (const systems::ParameterError& e) {
      throw UsageError(std::string(e.what()).rfind("--set-at", 0) == 0
                           ? std::string(e.what())
                           : "--set-at '" + text + "': " + e.what());
    }
    const double t = std::stod(text.substr(0, text.find(':')));
    if (t < 0 || t > duration)
      throw UsageError("--set-at '" + text + "': time " + NumberText(t) +
                       " s is outside the run; allowed [0, " + NumberText(duration) +
                       "] s (the run's duration)");
  }
}

nlohmann::json ParameterChangesJson(const std::vector<systems::ParameterChange>& changes) {
  nlohmann::json j = nlohmann::json::array();
  for (const systems::ParameterChange& c : changes)
    j.push_back({{"t", c.time}, {"name", c.name}, {"old", c.old_value}, {"new", c.new_value}});
  return j;
}

void WriteParameterChangesCsv(const std::vector<systems::ParameterChange>& changes,
                              const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << "t,name,old,new\n";
  for (const systems::ParameterChange& c : changes)
    out << NumberText(c.time) << ',' << c.name << ',' << NumberText(c.old_value) << ','
        << NumberText(c.new_value) << '\n';
  out.flush();
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
}

nlohmann::json LiveCountersJson(const std::string& address, const live::LiveCounters& c) {
  nlohmann::json clients = nlohmann::json::array();
  for (const live::LiveCounters::Client& k : c.clients)
    clients.push_back(
        {{"id", k.id}, {"remote", k.remote}, {"sent", k.sent}, {"dropped", k.dropped}});
  return {{"address", address},
          {"published", c.published},
          {"dropped_in_queue", c.dropped_in_queue},
          {"sent", c.sent},
          {"clients_total", c.clients_total},
          {"clients", clients}};
}

// ----------------------------------------------------------------------------- LiveRun

LiveRun::LiveRun(const LiveRequest& request, systems::Context* context, double tick_period,
                 std::string server_name)
    : request_(request) {
  live::FoxgloveServerOptions options = CheckLiveRequest(request);
  if (context != nullptr && request.tuned()) {
    tuner_ = std::make_unique<systems::ParameterTuner>(context, tick_period);
    for (const std::string& text : request.set_at) {
      try {
        tuner_->ScheduleText(text);
      } catch (const systems::ParameterError& e) {
        throw UsageError(e.what());
      }
    }
    if (!request.tune) tuner_->DisableSetting(request.tune_off_reason);
  }
  if (!request.serving()) return;
  options.name = std::move(server_name);
  options.tuner = tuner_.get();
  server_ = std::make_unique<live::FoxgloveServer>(options);
  sink_ = std::make_unique<live::LiveSink>(server_.get());
}

LiveRun::~LiveRun() {
  if (server_) server_->Stop();
}

void LiveRun::AddTrajectoryChannels(systems::Logger* logger, const TrajectoryRoles& roles) {
  if (!sink_) return;
  sink_->AttachTo(logger);
  const std::vector<std::string>& columns = logger->column_names();
  std::vector<std::string> interaction;
  for (const std::string* role :
       {&roles.force, &roles.position, &roles.velocity, &roles.intention, &roles.command})
    if (!role->empty() && std::find(columns.begin() + 1, columns.end(), *role) != columns.end())
      interaction.push_back(*role);
  if (!interaction.empty()) sink_->AddRowChannel("/trajectory/interaction", interaction);
  if (columns.size() > 1) sink_->AddAllColumns("/trajectory", kColumnsPerChannel);
}

void LiveRun::AddMonitorChannel(double min_period) {
  if (!sink_) return;
  monitor_ = sink_->AddChannel(
      "/monitor/lyapunov", "forcesync.Lyapunov",
      {{"V", live::LiveField::Kind::kNumber, ""}, {"bound", live::LiveField::Kind::kNumber, ""}},
      min_period);
}

void LiveRun::PublishMonitor(double t, double v, double bound) {
  if (monitor_ < 0) return;
  const double values[2] = {v, bound};
  sink_->Publish(monitor_, t, values);
}

void LiveRun::AddSupervisorChannel(double min_period) {
  if (!sink_) return;
  supervisor_ = sink_->AddChannel("/supervisor/state", "forcesync.SupervisorState",
                                  {{"code", live::LiveField::Kind::kNumber, ""},
                                   {"state", live::LiveField::Kind::kText, ""},
                                   {"fault", live::LiveField::Kind::kText, ""}},
                                  min_period);
}

void LiveRun::PublishSupervisor(double t, int code, std::string_view state,
                                std::string_view fault) {
  if (supervisor_ < 0) return;
  const double number = code;
  const std::string_view texts[2] = {state, fault};
  const std::span<const double> numbers(&number, 1);
  // A change of state is published at once, past the channel's throttle.
  if (code != last_supervisor_code_)
    server_->Publish(supervisor_, t, numbers, texts);
  else
    sink_->Publish(supervisor_, t, numbers, texts);
  last_supervisor_code_ = code;
}

int LiveRun::AddChannel(std::string topic, std::string schema_name,
                        std::vector<live::LiveField> fields, double min_period) {
  if (!sink_) return -1;
  return sink_->AddChannel(std::move(topic), std::move(schema_name), std::move(fields), min_period);
}

void LiveRun::Publish(int channel, double t, std::span<const double> numbers) {
  if (channel >= 0) sink_->Publish(channel, t, numbers);
}

void LiveRun::SetFinalTime(double t_final) {
  if (sink_ && t_final > 0) sink_->SetFinalTime(t_final);
}

void LiveRun::Start(const std::function<void(const std::string&)>& say) {
  if (!server_) return;
  server_->Start();
  if (say) say(server_->StartMessage());
  if (request_.wait_clients <= 0) return;
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(LiveRequest::kWaitLimit));
  while (server_->num_clients() < request_.wait_clients && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  // A client that just connected subscribes to the channels it was advertised.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
}

void LiveRun::Pace(double t) {
  if (!server_ || request_.speed <= 0) return;
  const auto now = std::chrono::steady_clock::now();
  if (!paced_) {
    paced_ = true;
    pace_start_ = now;
    pace_t0_ = t;
    return;
  }
  const auto due =
      pace_start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                        std::chrono::duration<double>((t - pace_t0_) / request_.speed));
  if (due > now) std::this_thread::sleep_until(due);
}

LiveOutcome LiveRun::Finish() {
  LiveOutcome o;
  o.tuned = tuner_ != nullptr;
  if (tuner_) o.changes = tuner_->changes();
  if (server_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    o.address = "ws://" + server_->url().substr(std::string_view("http://").size());
    o.counters = server_->counters();
    server_->Stop();
  }
  return o;
}

}  // namespace forcesync::study
