#include "study/simulation_comparison.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "config/csv_rows.h"

namespace forcesync::study {

namespace fs = std::filesystem;

namespace {

// t, the position and the force of a trajectory.csv, by their header names.
struct Series {
  std::vector<double> t, position, force;
};

Series ReadSeries(const fs::path& file, const ComparedSignals& signals) {
  std::optional<config::CsvRows> rows;
  try {
    rows.emplace(file);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(file.string() + ": cannot be read (" + e.what() + ")");
  }
  auto next = [&] {
    try {
      return rows->Next();
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(file.string() + ": " + e.what());
    }
  };
  if (!next()) throw std::runtime_error(file.string() + ": empty");
  const std::vector<std::string> names(rows->fields().begin(), rows->fields().end());
  auto column = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end())
      throw std::runtime_error(file.string() + ": no column '" + name + "' in its header");
    return static_cast<std::size_t>(it - names.begin());
  };
  const std::size_t ct = column("t"), cth = column(signals.position), ctau = column(signals.force);
  Series s;
  std::vector<double> row;
  while (next()) {
    const std::string where = file.string() + ":" + std::to_string(rows->line()) + ": ";
    const std::vector<std::string_view>& f = rows->fields();
    if (f.size() != names.size())
      throw std::runtime_error(where + std::to_string(f.size()) + " values for " +
                               std::to_string(names.size()) + " columns");
    row.clear();
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::optional<double> v = config::AnyNumberIn(f[i]);
      if (!v) throw std::runtime_error(where + "not a number in column " + std::to_string(i + 1));
      row.push_back(*v);
    }
    s.t.push_back(row[ct]);
    s.position.push_back(row[cth]);
    s.force.push_back(row[ctau]);
  }
  if (s.t.size() < 2) throw std::runtime_error(file.string() + ": fewer than two rows");
  return s;
}

nlohmann::json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(file.string() + ": not JSON (" + e.what() + ")");
  }
}

const nlohmann::json& Entry(const nlohmann::json& j, std::initializer_list<const char*> path,
                            const char* file) {
  const nlohmann::json* at = &j;
  std::string name;
  for (const char* key : path) {
    name += name.empty() ? key : std::string(".") + key;
    if (!at->is_object() || !at->contains(key))
      throw std::runtime_error(std::string(file) + ": no entry " + name);
    at = &(*at)[key];
  }
  if (!at->is_number()) throw std::runtime_error(std::string(file) + ": " + name + " not a number");
  return *at;
}

// The trailing mean of x over `window` samples (fewer at the start).
std::vector<double> TrailingMean(const std::vector<double>& x, long n, int window) {
  std::vector<double> mean(static_cast<std::size_t>(n));
  double sum = 0.0;
  for (long i = 0; i < n; ++i) {
    sum += x[i];
    if (i >= window) sum -= x[i - window];
    mean[i] = sum / static_cast<double>(std::min<long>(i + 1, window));
  }
  return mean;
}

// The largest difference of the signals' means over the common ticks, and the simulated mean's
// largest rate.
SignalAgreement Agree(const std::vector<double>& t, const std::vector<double>& hardware_samples,
                      const std::vector<double>& simulated_samples, long n, int window,
                      double delta, double resolution, double gain) {
  const std::vector<double> hardware = TrailingMean(hardware_samples, n, window);
  const std::vector<double> simulated =
      TrailingMean(simulated_samples, static_cast<long>(simulated_samples.size()), window);
  SignalAgreement a;
  a.resolution = resolution;
  // From the first full window on: a shorter mean is no mean of the dither.
  for (long i = window - 1; i < n; ++i) {
    const double e = std::abs(hardware[i] - simulated[i]);
    if (!(e <= a.max_error)) {  // NaN counts as the largest
      a.max_error = std::isnan(e) ? INFINITY : e;
      a.at_s = t[i];
    }
  }
  for (std::size_t i = static_cast<std::size_t>(window); i < simulated.size(); ++i)
    a.max_rate =
        std::max(a.max_rate, std::abs(simulated[i] - simulated[i - 1]) / (t[i] - t[i - 1]));
  a.tolerance = gain * (a.max_rate * delta + resolution);
  return a;
}

}  // namespace

HardwareTimingDifferences TimingDifferencesOf(const nlohmann::json& summary,
                                              const nlohmann::json* emulator_stop_line,
                                              const nlohmann::json* world_start_line) {
  HardwareTimingDifferences d;
  const double feedback =
      Entry(summary, {"hardware", "counters", "max_drive_feedback_age"}, "summary.json");
  const double sensor = Entry(summary, {"hardware", "counters", "max_sensor_age"}, "summary.json");
  d.max_sample_age_s = std::max(feedback, sensor);
  d.max_command_latency_s =
      1e-6 *
      Entry(summary, {"hardware", "latency", "command", "max"}, "summary.json").get<double>();
  if (emulator_stop_line)
    d.emulator_stall_s =
        1e-6 * Entry(*emulator_stop_line, {"longest_pass_gap_us"}, "the emulator's stop line")
                   .get<double>();
  if (world_start_line) {
    const double control =
        Entry(summary, {"hardware", "control_start_mono"}, "summary.json").get<double>();
    const double world =
        Entry(*world_start_line, {"mono"}, "the emulator's world start line").get<double>();
    if (control > 0) d.start_offset_s = std::abs(control - world);
  }
  return d;
}

SimulationComparison CompareWithSimulation(const fs::path& hardware_dir,
                                           const fs::path& simulation_dir,
                                           const fs::path& emulator_log, double angle_resolution,
                                           double torque_resolution, double averaging_window_s,
                                           double loop_gain, bool timing_modelled) {
  ComparedSignals wrist;
  wrist.position_resolution = angle_resolution;
  wrist.force_resolution = torque_resolution;
  return CompareWithSimulation(hardware_dir, simulation_dir, emulator_log, wrist,
                               averaging_window_s, loop_gain, timing_modelled);
}

SimulationComparison CompareWithSimulation(const fs::path& hardware_dir,
                                           const fs::path& simulation_dir,
                                           const fs::path& emulator_log,
                                           const ComparedSignals& signals,
                                           double averaging_window_s, double loop_gain,
                                           bool timing_modelled) {
  const double angle_resolution = signals.position_resolution;
  const double torque_resolution = signals.force_resolution;
  auto check = [](double v, const char* name) {
    if (!std::isfinite(v) || v < 0)
      throw std::invalid_argument(std::string(name) + " = " + std::to_string(v) +
                                  ": must be finite and >= 0");
  };
  check(angle_resolution, "the position's resolution");
  check(torque_resolution, "the force's resolution");
  check(averaging_window_s, "averaging_window_s");
  if (!std::isfinite(loop_gain) || loop_gain < 1)
    throw std::invalid_argument("loop_gain = " + std::to_string(loop_gain) +
                                ": must be finite and >= 1");
  const Series hw = ReadSeries(hardware_dir / "trajectory.csv", signals);
  const Series sim = ReadSeries(simulation_dir / "trajectory.csv", signals);
  const nlohmann::json summary = ReadJson(hardware_dir / "summary.json");
  std::optional<nlohmann::json> stop, world_start;
  if (!emulator_log.empty()) {
    std::ifstream in(emulator_log);
    if (!in) throw std::runtime_error(emulator_log.string() + ": cannot be read");
    for (std::string line; std::getline(in, line);) {
      const bool maybe_stop = line.find("\"kind\":\"stop\"") != std::string::npos;
      const bool maybe_start = line.find("\"kind\":\"start\"") != std::string::npos;
      if (!maybe_stop && !maybe_start) continue;
      try {
        nlohmann::json j = nlohmann::json::parse(line);
        const std::string src = j.value("src", ""), kind = j.value("kind", "");
        if (src == "emulator" && kind == "stop") stop = j;
        if (src == "world" && kind == "start" && !world_start) world_start = j;
      } catch (const nlohmann::json::exception&) {
      }
    }
    if (!stop)
      throw std::runtime_error(emulator_log.string() + ": no stop line (has the emulator ended?)");
  }
  SimulationComparison c;
  c.signals = signals;
  c.timing =
      TimingDifferencesOf(summary, stop ? &*stop : nullptr, world_start ? &*world_start : nullptr);
  const double period_hw = hw.t[1] - hw.t[0], period_sim = sim.t[1] - sim.t[0];
  if (std::abs(period_hw - period_sim) > 1e-9 * std::max(1.0, period_sim))
    throw std::runtime_error("the hardware run's period " + std::to_string(period_hw) +
                             " s is not the simulation's " + std::to_string(period_sim) +
                             " s: compare runs of the same configuration");
  c.timing.period_s = period_sim;
  c.timing.modelled = timing_modelled;
  const long n = static_cast<long>(std::min(hw.t.size(), sim.t.size()));
  c.ticks_compared = n;
  c.hardware_duration_s = hw.t.back();
  c.simulated_duration_s = sim.t.back();
  const double delta = c.timing.Total();
  c.window_ticks = std::max(1, static_cast<int>(std::lround(averaging_window_s / period_sim)));
  c.loop_gain = loop_gain;
  c.position = Agree(sim.t, hw.position, sim.position, n, c.window_ticks, delta, angle_resolution,
                     loop_gain);
  c.force =
      Agree(sim.t, hw.force, sim.force, n, c.window_ticks, delta, torque_resolution, loop_gain);
  return c;
}

std::string SimulationComparison::Describe() const {
  const ComparedSignals& n = signals;
  const char *x = n.position.c_str(), *xu = n.position_unit.c_str(), *f = n.force.c_str(),
             *fu = n.force_unit.c_str();
  char text[1400];
  std::snprintf(
      text, sizeof text,
      "%ld ticks (hardware %.3f s of %.3f s), means over %d ticks: max |d%s| %.3g %s at %.3f s "
      "(tolerance %.3g %s = %.3g x (max|%sdot| %.3g %s/s x delta + 1 count)), max |d%s| %.3g %s "
      "at %.3f s (tolerance %.3g %s = %.3g x (max|%sdot| %.3g %s/s x delta + 1 count)); delta "
      "%.2f ms = period %.2f + sample age %.2f + command latency %.2f + emulator stall %.2f + "
      "start offset %.2f ms%s: %s",
      ticks_compared, hardware_duration_s, simulated_duration_s, window_ticks, x,
      position.max_error, xu, position.at_s, position.tolerance, xu, loop_gain, x,
      position.max_rate, xu, f, force.max_error, fu, force.at_s, force.tolerance, fu, loop_gain, f,
      force.max_rate, fu, 1e3 * timing.Total(), 1e3 * timing.period_s,
      1e3 * timing.max_sample_age_s, 1e3 * timing.max_command_latency_s,
      1e3 * timing.emulator_stall_s, 1e3 * timing.start_offset_s,
      timing.modelled ? " (the period and the latency within it modelled: not in delta)" : "",
      pass() ? "agree" : "DISAGREE");
  return text;
}

nlohmann::json SimulationComparison::ToJson() const {
  auto signal = [](const SignalAgreement& s) {
    return nlohmann::json{{"max_error", s.max_error},   {"at", s.at_s},
                          {"tolerance", s.tolerance},   {"max_rate", s.max_rate},
                          {"resolution", s.resolution}, {"pass", s.pass()}};
  };
  return {{"ticks", ticks_compared},
          {"window_ticks", window_ticks},
          {"loop_gain", loop_gain},
          {"hardware_duration", hardware_duration_s},
          {"simulated_duration", simulated_duration_s},
          {"timing",
           {{"delta", timing.Total()},
            {"period", timing.period_s},
            {"max_sample_age", timing.max_sample_age_s},
            {"max_command_latency", timing.max_command_latency_s},
            {"emulator_stall", timing.emulator_stall_s},
            {"start_offset", timing.start_offset_s},
            {"modelled", timing.modelled}}},
          {signals.position, signal(position)},
          {signals.force, signal(force)},
          {"pass", pass()}};
}

}  // namespace forcesync::study
