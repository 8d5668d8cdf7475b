#include "diagrams/loop_keys.h"

#include <limits>
#include <stdexcept>

#include "control/intention_law_registry.h"

namespace forcesync::diagrams::loop_keys {
namespace {

using config::AnyFinite;
using config::Closed;
using config::Interval;
using config::NonNegative;
using config::Positive;
using config::PositiveOrInfinite;
using C = RigConfig;

std::string Replace(std::string s, const std::string& what, const std::string& with) {
  for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + with.size()))
    s.replace(at, what.size(), with);
  return s;
}

/// A key of the settings every estimator reads.
Entry ForEstimators(Entry e) {
  return std::move(e).UsedBy(EstimatorLawNames(), [](const C& c) { return HasEstimator(c); });
}

/// The entry of one of a law's keys, stored in loop.laws.
Entry LawEntry(const control::IntentionLaw& law, const control::LawKey& k,
               const InteractionUnits& units) {
  using Kind = control::LawKey::Kind;
  const std::string key = k.key;
  Entry e{key, WithUnits(k.help, units), nullptr, nullptr};
  switch (k.kind) {
    case Kind::kNumber: {
      e.get = [key](const C& c) { return config::FormatNumber(c.loop.laws.Number(key)); };
      e.set = [key](C& c, std::string_view name, std::string_view v) {
        c.loop.laws.SetNumber(key, config::ParseNumber(name, v));
      };
      e.number = [key](const C& c) { return c.loop.laws.Number(key); };
      Interval i = k.interval;
      i.unit = WithUnits(i.unit, units);
      std::move(e).Allowed(i);  // the builders change e in place
      break;
    }
    case Kind::kWhole: {
      const std::int64_t lo = k.lo, hi = k.hi;
      e.get = [key](const C& c) { return std::to_string(c.loop.laws.Whole(key)); };
      e.set = [key, lo, hi](C& c, std::string_view name, std::string_view v) {
        c.loop.laws.SetNumber(key, static_cast<double>(config::ParseWhole(name, v, lo, hi)));
      };
      e.number = [key](const C& c) { return c.loop.laws.Number(key); };
      e.whole_range = std::pair{lo, hi};
      e.allowed = "a whole number from " + std::to_string(lo) + " to " + std::to_string(hi);
      break;
    }
    case Kind::kFlag:
      e.get = [key](const C& c) { return std::string(config::BoolText(c.loop.laws.Flag(key))); };
      e.set = [key](C& c, std::string_view name, std::string_view v) {
        c.loop.laws.SetNumber(key, config::ParseBool(name, v) ? 1.0 : 0.0);
      };
      e.allowed = "true | false";
      break;
    case Kind::kChoice: {
      std::vector<std::string> names = k.names;
      e.get = [key](const C& c) { return c.loop.laws.Text(key); };
      e.set = [key, names](C& c, std::string_view name, std::string_view v) {
        std::vector<std::string_view> views(names.begin(), names.end());
        const size_t i = config::ParseChoice(name, v, views);
        c.loop.laws.SetText(key, names[i]);
      };
      std::vector<std::string_view> views(names.begin(), names.end());
      e.allowed = config::ChoicesText(views);
      break;
    }
  }
  const std::string name = law.name;
  std::move(e).UsedBy(name, [name](const C& c) { return c.loop.law == name; });
  if (k.applies) {
    auto applies = k.applies;
    std::move(e).When(k.condition, [applies](const C& c) { return applies(c.loop.laws); });
  }
  return e;
}

}  // namespace

std::string WithUnits(std::string text, const InteractionUnits& units) {
  text = Replace(std::move(text), "{force}", units.force);
  text = Replace(std::move(text), "{position}", units.position);
  return Replace(std::move(text), "{velocity}", units.velocity);
}

std::string EstimatorLawNames() {
  std::string names;
  for (const control::IntentionLaw& l : control::IntentionLawRegistry::Global().laws())
    if (l.has_estimator()) names += (names.empty() ? "" : ", ") + l.name;
  return names;
}

bool HasEstimator(const RigConfig& c) {
  const control::IntentionLaw* l = control::IntentionLawRegistry::Global().Find(c.loop.law);
  return l != nullptr && l->has_estimator();
}

void AddRunKeys(Table* t, const std::string& duration_help) {
  using config::ChoiceKey;
  using config::NumberKey;
  t->Add(ChoiceKey<C>("run.scenario", "the case of the study (the intention x_h(t))",
                      [](C& c) -> Scenario& { return c.loop.scenario; },
                      {{"point-to-point", Scenario::kPointToPoint},
                       {"periodic", Scenario::kPeriodic},
                       {"arbitrary", Scenario::kArbitrary}}));
  std::vector<std::pair<std::string_view, std::string>> laws;
  for (const control::IntentionLaw& l : control::IntentionLawRegistry::Global().laws())
    laws.emplace_back(l.name, l.name);  // the registry's strings outlive the table
  t->Add(ChoiceKey<C>(
      "run.controller",
      "the controller: damping control (impedance) or a law of the rest position "
      "(a registered intention law)",
      [](C& c) -> std::string& { return c.loop.law; }, laws));
  Interval duration = Closed(1e-6, 1e6, "s");
  duration.allow_zero = true;
  t->Add(NumberKey<C>("run.duration", duration_help, [](C& c) -> double& {
           return c.loop.duration;
         }).Allowed(duration));
  t->Add(NumberKey<C>("controller.period", "controller sample period dt [s]", [](C& c) -> double& {
           return c.loop.controller_period;
         }).Allowed(Closed(1e-6, 0.1, "s")));
  t->Add(NumberKey<C>("log.period", "trajectory row period [s] (rows are bounded: --max-rows)",
                      [](C& c) -> double& { return c.loop.log_period; })
             .Allowed(Positive("s")));
  t->Add(ChoiceKey<C>("plots.renderer",
                      "what draws the PNG figures: in process (libpng + FreeType, DejaVu Sans), "
                      "or gnuplot (pngcairo, one process for all figures)",
                      [](C& c) -> analysis::PlotRenderer& { return c.loop.plots_renderer; },
                      {{"builtin", analysis::PlotRenderer::kBuiltin},
                       {"gnuplot", analysis::PlotRenderer::kGnuplot}}));
}

void AddHumanKeys(Table* t, const InteractionUnits& u) {
  using config::NumberKey;
  t->Add(NumberKey<C>("human.c_h", "limb damping c_h [" + u.damping + "]", [](C& c) -> double& {
           return c.loop.human.c_h;
         }).Allowed(NonNegative(u.damping)));
  t->Add(NumberKey<C>("human.k_h", "limb stiffness k_h [" + u.stiffness + "]", [](C& c) -> double& {
           return c.loop.human.k_h;
         }).Allowed(Positive(u.stiffness)));
  t->Add(NumberKey<C>("human.k1", "uncertainty coefficient k1 [" + u.stiffness + "]",
                      [](C& c) -> double& { return c.loop.human.k1; })
             .Allowed(NonNegative(u.stiffness)));
  t->Add(NumberKey<C>("human.k2", "uncertainty coefficient k2 [" + u.damping + "]",
                      [](C& c) -> double& { return c.loop.human.k2; })
             .Allowed(NonNegative(u.damping)));
  t->Add(NumberKey<C>("human.adaptation_rate",
                      "rate [1/s] at which the intention x_h moves towards the robot; 0 = fixed "
                      "intention",
                      [](C& c) -> double& { return c.loop.human.adaptation_rate; })
             .Allowed(Closed(0.0, 1e12, "1/s")));
}

void AddIntentionCsvKey(Table* t, const InteractionUnits& u) {
  t->Add(config::TextKey<C>("intention.csv",
                            "recorded intention, CSV 't,x_h' with x_h in " + u.position +
                                " (replaces the scenario's curve)",
                            [](C& c) -> std::string& { return c.loop.intention_csv; })
             .Allowed("a file path, or empty"));
}

void AddSensorKeys(Table* t, const InteractionUnits& u, const std::string& what) {
  using config::NumberKey;
  t->Add(NumberKey<C>("sensor.bias", what + " sensor bias [" + u.force + "]", [](C& c) -> double& {
           return c.loop.sensor.bias;
         }).Allowed(AnyFinite(u.force)));
  t->Add(NumberKey<C>("sensor.noise", what + " sensor noise standard deviation [" + u.force + "]",
                      [](C& c) -> double& { return c.loop.sensor.noise_stddev; })
             .Allowed(NonNegative(u.force)));
  t->Add(config::WholeKey<C>(
             "sensor.seed", what + " sensor noise seed",
             [](C& c) -> std::uint64_t& { return c.loop.sensor.seed; }, 0,
             std::numeric_limits<std::int64_t>::max())
             .Allowed("a whole number >= 0")
             .When("sensor.noise > 0", [](const C& c) { return c.loop.sensor.noise_stddev > 0; }));
  t->Add(config::WholeKey<C>(
             "sensor.delay", what + " sensor delay [controller ticks]",
             [](C& c) -> int& { return c.loop.sensor.delay_ticks; }, 0, 100000)
             .Allowed("0 to 100000 ticks"));
}

void AddImpedanceKeys(Table* t, const InteractionUnits& u) {
  using config::NumberKey;
  t->Add(NumberKey<C>("impedance.m_d", "impedance mass m_d [" + u.mass + "]", [](C& c) -> double& {
           return c.loop.m_d;
         }).Allowed(Positive(u.mass)));
  t->Add(NumberKey<C>("impedance.c_d", "impedance damping c_d [" + u.damping + "]",
                      [](C& c) -> double& { return c.loop.c_d; })
             .Allowed(Positive(u.damping)));
  t->Add(NumberKey<C>("impedance.g_d", "impedance stiffness g_d [" + u.stiffness + "]",
                      [](C& c) -> double& { return c.loop.g_d; })
             .Allowed(NonNegative(u.stiffness)));
}

void AddLawKeys(Table* t, const InteractionUnits& u) {
  using config::NumberKey;
  for (const control::IntentionLaw& law : control::IntentionLawRegistry::Global().laws())
    for (const control::LawKey& k : law.keys) t->Add(LawEntry(law, k, u));
  // The one gain of release 0.2's arm, now one per law (as the wrist always had).
  Entry gamma{"estimator.gamma", "adaptation/learning gain gamma of every law",
              [](const C& c) { return config::FormatNumber(c.loop.laws.Number("adaptive.gamma")); },
              [](C& c, std::string_view k, std::string_view v) {
                const double g = config::ParseNumber(k, v);
                for (const char* key : {"adaptive.gamma", "learning.gamma", "nn.gamma"})
                  c.loop.laws.SetNumber(key, g);
              }};
  t->Add(std::move(gamma)
             .UsedBy("adaptive, learning, nn",
                     [](const C& c) {
                       return c.loop.law == "adaptive" || c.loop.law == "learning" ||
                              c.loop.law == "nn";
                     })
             .Deprecated("adaptive.gamma, learning.gamma, nn.gamma"));

  t->Add(ForEstimators(config::ChoiceKey<C>(
      "estimator.c_h_law",
      "sign of the c_h law of (18): paper (dc/dt = -gamma xdot f) or corrected (+gamma xdot "
      "f)",
      [](C& c) -> control::CHatLaw& { return c.loop.law_options.c_h_law; },
      {{"paper", control::CHatLaw::kPaper}, {"corrected", control::CHatLaw::kCorrected}})));
  t->Add(ForEstimators(config::ChoiceKey<C>(
      "estimator.gamma_reading",
      "how the gains gamma are read: continuous (d theta/dt = -gamma Y f) or per-tick (theta <- "
      "theta - gamma Y f each tick, the continuous gain gamma/controller.period; the learning "
      "memory is per sample in both)",
      [](C& c) -> control::GammaReading& { return c.loop.law_options.gamma_reading; },
      {{"continuous", control::GammaReading::kContinuous},
       {"per-tick", control::GammaReading::kPerTick}})));
  auto robust = [&](const char* key, std::string help, Interval allowed,
                    double control::IntentionLawOptions::*field) {
    t->Add(ForEstimators(NumberKey<C>(key, std::move(help), [field](C& c) -> double& {
                           return c.loop.law_options.*field;
                         }).Allowed(std::move(allowed))));
  };
  robust("robust.boundary_layer",
         "boundary layer phi [" + u.force + "]: sat(f/phi) for sgn(f) in (16), (18), (21); 0 = sgn",
         NonNegative(u.force), &control::IntentionLawOptions::boundary_layer);
  robust("robust.dead_zone", "dead zone d [" + u.force + "] on f in the estimator laws; 0 = off",
         NonNegative(u.force), &control::IntentionLawOptions::dead_zone);
  robust("robust.estimator_sigma",
         "sigma-modification [1/s] of the estimators (leak to the initial estimate); 0 = off",
         NonNegative("1/s"), &control::IntentionLawOptions::sigma);
  robust("robust.c_h_hat_max", "projection |c_h_hat| <= max [s]; inf = off",
         PositiveOrInfinite("s"), &control::IntentionLawOptions::c_h_hat_max);
  robust("robust.k1_hat_max", "projection |k1_hat| <= max; inf = off", PositiveOrInfinite(""),
         &control::IntentionLawOptions::k1_hat_max);
  robust("robust.k2_hat_max", "projection |k2_hat| <= max [s]; inf = off", PositiveOrInfinite("s"),
         &control::IntentionLawOptions::k2_hat_max);
}

void AddShaperKey(Table* t) {
  t->Add(config::NumberKey<C>("shaper.omega", "reference shaper natural frequency [rad/s]",
                              [](C& c) -> double& { return c.loop.shaper_omega; })
             .Allowed(Positive("rad/s")));
}

void AddIntegratorKeys(Table* t) {
  using config::NumberKey;
  t->Add(config::ChoiceKey<C>("integrator.method", "the integration method",
                              [](C& c) -> systems::IntegratorKind& { return c.loop.integrator; },
                              {{"cvode-adams", systems::IntegratorKind::kCvodeAdams},
                               {"cvode-bdf", systems::IntegratorKind::kCvodeBdf},
                               {"dopri5", systems::IntegratorKind::kDopri5},
                               {"rk4", systems::IntegratorKind::kRk4}}));
  // Their lower bounds bound the integrator steps per simulated second (≤ 1e7 for rk4 and any
  // max_step).
  const std::string error_controlled = "cvode-adams, cvode-bdf, dopri5";
  auto is_rk4 = [](const C& c) { return c.loop.integrator == systems::IntegratorKind::kRk4; };
  auto not_rk4 = [](const C& c) { return c.loop.integrator != systems::IntegratorKind::kRk4; };
  Interval rtol = Closed(1e-12, 1.0);
  rtol.hi_closed = false;
  t->Add(NumberKey<C>("integrator.rtol", "relative tolerance",
                      [](C& c) -> double& { return c.loop.settings.rtol; })
             .Allowed(rtol)
             .When(error_controlled, not_rk4));
  Interval atol = NonNegative();
  atol.lo = 1e-15;
  t->Add(NumberKey<C>("integrator.atol", "absolute tolerance",
                      [](C& c) -> double& { return c.loop.settings.atol; })
             .Allowed(atol)
             .When(error_controlled, not_rk4));
  Interval max_step = NonNegative("s");
  max_step.lo = 1e-7;
  max_step.allow_inf_hi = true;
  t->Add(NumberKey<C>("integrator.max_step", "largest step [s] (inf = none)",
                      [](C& c) -> double& { return c.loop.settings.max_step; })
             .Allowed(max_step)
             .When(error_controlled, not_rk4));
  Interval fixed = NonNegative("s");
  fixed.lo = 1e-7;
  t->Add(NumberKey<C>("integrator.fixed_step", "rk4 step [s]",
                      [](C& c) -> double& { return c.loop.settings.fixed_step; })
             .Allowed(fixed)
             .When("rk4", is_rk4));
  Interval initial = NonNegative("s");
  initial.lo = 1e-9;
  initial.allow_zero = true;
  t->Add(NumberKey<C>("integrator.initial_step", "first step after each event [s] (0 = automatic)",
                      [](C& c) -> double& { return c.loop.settings.initial_step; })
             .Allowed(initial)
             .When(error_controlled, not_rk4));
}

void AddMonitorKeys(Table* t, const InteractionUnits& u) {
  using config::FlagKey;
  using config::NumberKey;
  t->Add(FlagKey<C>("monitor.lyapunov", "watch Theorems 1-3 and Lemma 2 along the run",
                    [](C& c) -> bool& { return c.loop.monitors.lyapunov; }));
  t->Add(FlagKey<C>("monitor.stop", "stop the run when the corrected Lemma 2 inequality breaks",
                    [](C& c) -> bool& { return c.loop.monitors.stop; }));
  t->Add(NumberKey<C>("monitor.tolerance", "relative tolerance of each tick interval's inequality",
                      [](C& c) -> double& { return c.loop.monitors.tolerance; })
             .Allowed(NonNegative()));
  t->Add(NumberKey<C>("monitor.state_bound", "bound of |state| for 'every state bounded'",
                      [](C& c) -> double& { return c.loop.monitors.state_bound; })
             .Allowed(Positive()));
  t->Add(NumberKey<C>("monitor.converged_rms",
                      "f -> 0: RMS of f over the last quarter below this [" + u.force + "]",
                      [](C& c) -> double& { return c.loop.monitors.converged_rms; })
             .Allowed(Positive(u.force)));
}

void AddMetricsKeys(Table* t, const InteractionUnits& u) {
  t->Add(config::NumberKey<C>("metrics.threshold",
                              "threshold of the metrics' 'time below' [" + u.force + "]",
                              [](C& c) -> double& { return c.loop.metrics_threshold; })
             .Allowed(Positive(u.force)));
}

}  // namespace forcesync::diagrams::loop_keys
