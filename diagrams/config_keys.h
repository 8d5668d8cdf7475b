#pragma once

#include <charconv>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "analysis/plot_renderer.h"
#include "diagrams/force_sensor_chain.h"
#include "diagrams/study_cases.h"
#include "control/learning_estimator.h"
#include "systems/simulation/integrator.h"

/// What the config structs of the loops (PaperLoopConfig, WristLoopConfig) share: a table of
/// dotted keys, each with a getter, a setter, its meaning, its allowed values (checked from the
/// table for numbers), the controllers that use it and when it is in effect, and the parsers and
/// range checks the setters and Validate() use. One message format for all of them: "<key>:
/// '<text>' is not a number", "<key> = <value> is out of range; allowed: <range>", "unknown key
/// '<key>'; known keys: …".
///
/// One key style: every key is dotted and grouped (`run.duration`, `controller.period`,
/// `integrator.method`, …). The spellings of release 0.1 (`duration`, `controller_period`,
/// `integrator`, …, see RenamedKeys()) are still accepted for one release: SetValue maps them to
/// the new key and returns the new name, so that the caller can warn (DeprecationMessage).
namespace forcesync::diagrams::config_keys {

/// The value as the key table shows it (12 significant digits).
std::string Format(double v);
/// A short form for ranges: %g with the exponent trimmed ("1e-6", "1e6", "0.1").
std::string FormatShort(double v);
/// The whole of `text` as a double; std::invalid_argument naming `key` otherwise.
double ParseNumber(std::string_view key, std::string_view text);
/// "true|1|yes" or "false|0|no"; std::invalid_argument naming `key` otherwise.
bool ParseBool(std::string_view key, std::string_view text);
/// "impedance|constant|zero".
control::LearningSeed ParseLearningSeed(std::string_view key, std::string_view text);
std::string_view LearningSeedName(control::LearningSeed seed);
/// Throws std::invalid_argument "<key> = <value> is out of range; allowed: <allowed>" unless ok.
void Require(bool ok, std::string_view key, double value, const std::string& allowed);

/// The whole of `text` as a whole number ≥ 0 of type Int; std::invalid_argument naming `key`.
template <typename Int>
Int ParseCount(std::string_view key, std::string_view text) {
  Int v = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  // from_chars takes a sign for signed types; "−2 ticks" is as malformed as "1.5 ticks".
  bool negative = false;
  if constexpr (std::is_signed_v<Int>) negative = v < 0;
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty() || negative)
    throw std::invalid_argument(std::string(key) + ": '" + std::string(text) +
                                "' is not a whole number >= 0");
  return v;
}

/// The allowed values of a numeric key: an interval with open or closed ends (an infinite end is
/// open: NaN and ±inf are refused, unless `allow_inf_hi` admits +inf) and the unit shown after
/// it. Text() is what `forcesync keys` and the refusal print ("> 0", ">= 0 s", "(0, 1)",
/// "[1e-6, 0.1] s", "finite m": the unit, if any, last), or `text` if set.
struct Interval {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_closed = false;
  bool hi_closed = false;
  bool allow_inf_hi = false;  ///< +inf is allowed (e.g. "no largest step")
  bool allow_zero = false;    ///< 0 is allowed besides the interval (a "0 = automatic" sentinel)
  std::string unit = {};
  std::string text = {};  ///< overrides the generated text

  bool Contains(double v) const;
  std::string Text() const;
};
/// (0, inf), ">= 0", any finite value, [lo, hi], (lo, hi], with an optional unit.
Interval Positive(std::string unit = "");
Interval NonNegative(std::string unit = "");
Interval AnyFinite(std::string unit = "");
Interval Closed(double lo, double hi, std::string unit = "");
Interval OpenClosed(double lo, double hi, std::string unit = "");
Interval Open(double lo, double hi, std::string unit = "");

/// Which controllers use a key, as a bit set over Controller (bit i = Controller value i).
using ControllerSet = unsigned;
constexpr ControllerSet Bit(Controller c) { return 1u << static_cast<unsigned>(c); }
inline constexpr ControllerSet kAllControllers = Bit(Controller::kImpedance) |
                                                 Bit(Controller::kAdaptive) |
                                                 Bit(Controller::kLearning) | Bit(Controller::kNn);
inline constexpr ControllerSet kEstimatorControllers =
    Bit(Controller::kAdaptive) | Bit(Controller::kLearning) | Bit(Controller::kNn);
/// "all", "learning", "adaptive, learning, nn".
std::string ControllerSetText(ControllerSet set);

/// One dotted key of a config struct: how to read it, write it, what it means, what it allows,
/// and where it is in effect.
template <class Config>
struct Entry {
  const char* key;
  const char* help;
  std::function<std::string(const Config&)> get;
  std::function<void(Config&, std::string_view key, std::string_view)> set;
  /// The allowed values as `forcesync keys` shows them ("point-to-point | periodic", "> 0 s").
  std::string allowed = {};
  /// A numeric key: its value, checked against `interval` by CheckRanges (unset: the config's
  /// Validate() checks it, if it needs checking).
  std::function<double(const Config&)> number = {};
  std::optional<Interval> interval = {};
  /// The controllers whose loop reads the key (`forcesync keys`, unused-key warnings).
  ControllerSet controllers = kAllControllers;
  /// When the key is in effect besides the controller (the scenario, the integrator, the drive
  /// mode); null = always. `condition` says it in words ("point-to-point", "rk4").
  std::function<bool(const Config&)> applies = {};
  std::string condition = {};

  /// Builders for the table: `Number(…).Allowed(Positive("s")).For(kEstimatorControllers)`.
  Entry&& Allowed(Interval i) && {
    allowed = i.Text();
    interval = std::move(i);
    return std::move(*this);
  }
  Entry&& Allowed(std::string text) && {
    allowed = std::move(text);
    return std::move(*this);
  }
  Entry&& For(ControllerSet set) && {
    controllers = set;
    return std::move(*this);
  }
  Entry&& When(std::string text, std::function<bool(const Config&)> in_effect) && {
    condition = std::move(text);
    applies = std::move(in_effect);
    return std::move(*this);
  }
  /// Whether the key matters for `config` (its controller uses it and it applies).
  bool InEffect(const Config& config, Controller controller) const {
    return (controllers & Bit(controller)) != 0 && (!applies || applies(config));
  }
};

/// A key for a double member of the config.
template <class Config>
Entry<Config> Number(const char* key, const char* help, double Config::*member) {
  Entry<Config> e{key, help, [member](const Config& c) { return Format(c.*member); },
                  [member](Config& c, std::string_view k, std::string_view v) {
                    c.*member = ParseNumber(k, v);
                  }};
  e.number = [member](const Config& c) { return c.*member; };
  return e;
}

/// A key for a double reached through `get(Config&) -> double&` (a nested member).
template <class Config, class Get>
Entry<Config> NumberAt(const char* key, const char* help, Get get) {
  Entry<Config> e{
      key, help, [get](const Config& c) { return Format(get(const_cast<Config&>(c))); },
      [get](Config& c, std::string_view k, std::string_view v) { get(c) = ParseNumber(k, v); }};
  e.number = [get](const Config& c) { return get(const_cast<Config&>(c)); };
  return e;
}

/// The help texts and unit of the sensor.* keys (literals: the table keeps the pointers).
struct SensorKeyTexts {
  const char* bias;   ///< "force sensor bias [N]"
  const char* noise;  ///< "force sensor noise standard deviation [N]"
  const char* seed;   ///< "force sensor noise seed"
  const char* delay;  ///< "force sensor delay [controller ticks]"
  const char* unit;   ///< "N"
};

/// The sensor.* keys of a config's `sensor` member (SensorSettings): bias, noise, seed, delay.
template <class Config>
std::vector<Entry<Config>> SensorEntries(const SensorKeyTexts& text) {
  using C = Config;
  const char* unit = text.unit;
  std::vector<Entry<Config>> t;
  t.push_back(NumberAt<C>("sensor.bias", text.bias, [](C& c) -> double& {
                return c.sensor.bias;
              }).Allowed(AnyFinite(unit)));
  t.push_back(NumberAt<C>("sensor.noise", text.noise, [](C& c) -> double& {
                return c.sensor.noise_stddev;
              }).Allowed(NonNegative(unit)));
  t.push_back(Entry<C>{
      "sensor.seed", text.seed, [](const C& c) { return std::to_string(c.sensor.seed); },
      [](C& c, std::string_view k, std::string_view v) {
        c.sensor.seed = ParseCount<std::uint64_t>(k, v);
      }}.Allowed("a whole number >= 0")
                  .When("sensor.noise > 0", [](const C& c) { return c.sensor.noise_stddev > 0; }));
  Entry<C> delay{"sensor.delay", text.delay,
                 [](const C& c) { return std::to_string(c.sensor.delay_ticks); },
                 [](C& c, std::string_view k, std::string_view v) {
                   c.sensor.delay_ticks = ParseCount<int>(k, v);
                 }};
  delay.number = [](const C& c) { return static_cast<double>(c.sensor.delay_ticks); };
  Interval ticks = Closed(0, 100000);
  ticks.text = "0 to 100000 ticks";
  t.push_back(std::move(delay).Allowed(ticks));
  return t;
}

/// The integrator.* settings of a config's `settings` member (the rtol … initial_step keys),
/// in effect for the error-controlled methods or for rk4. Their lower bounds bound the integrator
/// steps per simulated second (≤ 1e7 for rk4 and any max_step).
/// plots.renderer: what draws the run's PNG figures (analysis::PlotRenderer;
/// Config::plots_renderer). It changes no result, only how the figures are made.
template <class Config>
Entry<Config> PlotsRendererEntry() {
  return Entry<Config>{
      "plots.renderer",
      "what draws the PNG figures: in process (libpng + FreeType, DejaVu Sans), "
      "or gnuplot (pngcairo, one process for all figures)",
      [](const Config& c) { return std::string(analysis::PlotRendererName(c.plots_renderer)); },
      [](Config& c, std::string_view k, std::string_view v) {
        c.plots_renderer = analysis::ParsePlotRenderer(k, v);
      }}
      .Allowed("builtin | gnuplot");
}

template <class Config>
std::vector<Entry<Config>> IntegratorEntries(
    systems::IntegratorSettings Config::*settings, const std::string& error_controlled_text,
    const std::function<bool(const Config&)>& error_controlled,
    const std::function<bool(const Config&)>& rk4) {
  auto at = [settings](double systems::IntegratorSettings::*field) {
    return [settings, field](Config& c) -> double& { return (c.*settings).*field; };
  };
  std::vector<Entry<Config>> t;
  Interval rtol = Closed(1e-12, 1.0);
  rtol.hi_closed = false;
  t.push_back(NumberAt<Config>("integrator.rtol", "relative tolerance",
                               at(&systems::IntegratorSettings::rtol))
                  .Allowed(rtol)
                  .When(error_controlled_text, error_controlled));
  Interval atol = NonNegative();
  atol.lo = 1e-15;
  t.push_back(NumberAt<Config>("integrator.atol", "absolute tolerance",
                               at(&systems::IntegratorSettings::atol))
                  .Allowed(atol)
                  .When(error_controlled_text, error_controlled));
  Interval max_step = NonNegative("s");
  max_step.lo = 1e-7;
  max_step.allow_inf_hi = true;
  t.push_back(NumberAt<Config>("integrator.max_step", "largest step [s] (inf = none)",
                               at(&systems::IntegratorSettings::max_step))
                  .Allowed(max_step)
                  .When(error_controlled_text, error_controlled));
  Interval fixed = NonNegative("s");
  fixed.lo = 1e-7;
  t.push_back(NumberAt<Config>("integrator.fixed_step", "rk4 step [s]",
                               at(&systems::IntegratorSettings::fixed_step))
                  .Allowed(fixed)
                  .When("rk4", rk4));
  Interval initial = NonNegative("s");
  initial.lo = 1e-9;
  initial.allow_zero = true;
  t.push_back(NumberAt<Config>("integrator.initial_step",
                               "first step after each event [s] (0 = automatic)",
                               at(&systems::IntegratorSettings::initial_step))
                  .Allowed(initial)
                  .When(error_controlled_text, error_controlled));
  return t;
}

/// A key renamed by the one-key-style change: `old_key` is accepted until release `until` and
/// means `new_key`.
struct RenamedKey {
  const char* old_key;
  const char* new_key;
};
/// scenario → run.scenario, controller → run.controller, duration → run.duration,
/// controller_period → controller.period, log_period → log.period, integrator →
/// integrator.method (for both rigs).
std::span<const RenamedKey> RenamedKeys();
/// The new name of a deprecated spelling, or nullopt.
std::optional<std::string_view> NewNameOf(std::string_view old_key);
/// The canonical name of `key`: its new name if it is a deprecated spelling, else `key`.
std::string_view CanonicalKey(std::string_view key);
/// "key 'controller_period' is deprecated: use 'controller.period' (the old name is accepted
/// until forcesync 0.3)".
std::string DeprecationMessage(std::string_view old_key, std::string_view new_key);

/// The entry of `key` (its canonical name) in `table`, or nullptr.
template <class Config>
const Entry<Config>* Find(const std::vector<Entry<Config>>& table, std::string_view key) {
  const std::string_view canonical = CanonicalKey(key);
  for (const Entry<Config>& e : table)
    if (canonical == e.key) return &e;
  return nullptr;
}

/// Sets `key` of `config` from `table`; the config is unchanged on error. Returns the key's
/// canonical name (`key` itself, or the new name of a deprecated spelling, which the caller should
/// report with DeprecationMessage). Throws std::invalid_argument naming the key and, for an
/// unknown key, listing the known ones.
template <class Config>
std::string SetValue(const std::vector<Entry<Config>>& table, Config& config, std::string_view key,
                     std::string_view value) {
  if (const Entry<Config>* e = Find(table, key)) {
    Config copy = config;
    e->set(copy, e->key, value);
    config = std::move(copy);
    return e->key;
  }
  std::string known;
  for (const Entry<Config>& e : table) known += (known.empty() ? "" : ", ") + std::string(e.key);
  throw std::invalid_argument("unknown key '" + std::string(key) + "'; known keys: " + known);
}

/// Checks every numeric key of `table` that has an interval; std::invalid_argument as Require.
template <class Config>
void CheckRanges(const std::vector<Entry<Config>>& table, const Config& config) {
  for (const Entry<Config>& e : table)
    if (e.number && e.interval) {
      const double v = e.number(config);
      Require(e.interval->Contains(v), e.key, v, e.interval->Text());
    }
}

/// Every key of `table` with its current value in `config` and its meaning, as Config::KeyInfo
/// ({key, value, help} and, if KeyInfo has them, allowed, used_by).
template <class Config>
std::vector<typename Config::KeyInfo> Keys(const std::vector<Entry<Config>>& table,
                                           const Config& config) {
  std::vector<typename Config::KeyInfo> out;
  for (const Entry<Config>& e : table) {
    typename Config::KeyInfo info;
    info.key = e.key;
    info.value = e.get(config);
    info.help = e.help;
    if constexpr (requires { info.allowed; }) info.allowed = e.allowed;
    if constexpr (requires { info.used_by; })
      info.used_by = ControllerSetText(e.controllers) +
                     (e.condition.empty() ? std::string() : "; " + e.condition);
    out.push_back(std::move(info));
  }
  return out;
}

}  // namespace forcesync::diagrams::config_keys
