#include "diagrams/stability_monitors.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <sstream>
#include <stdexcept>

#include "analysis/least_squares_accumulator.h"
#include "control/intention_law_registry.h"
#include "control/learning_estimator.h"
#include "control/rbf_estimator.h"
#include "diagrams/intention_source.h"
#include "diagrams/rig_config.h"
#include "systems/framework/context.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/flat_system.h"
#include "systems/simulation/simulator.h"

namespace forcesync::diagrams {
namespace {

constexpr int kPaper = 0, kCorrected = 1;
constexpr int kPlain = 0, kLemma2 = 1;
constexpr int kStateScanTicks = 10;  // "every state bounded" is checked every 10 ticks
constexpr const char* kReadingName[2] = {"paper", "corrected"};
constexpr const char* kFormName[2] = {"plain", "lemma2"};

int CheckIndex(int reading, int form) { return 2 * reading + form; }

std::string Num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace

StabilityMonitors::StabilityMonitors(const systems::Diagram& diagram, LoopSignals signals,
                                     const RigConfig& config)
    : diagram_(&diagram),
      signals_(std::move(signals)),
      settings_(config.loop.monitors),
      integrator_(config.loop.integrator),
      integrator_settings_(config.loop.settings),
      c_h_law_(control::CHatLawName(config.loop.law_options.c_h_law)),
      gamma_reading_(control::GammaReadingName(config.loop.law_options.gamma_reading)),
      dt_(config.loop.controller_period),
      gamma_(0.0),
      k_h_(config.loop.human.k_h) {
  if (!signals_.force.valid() || !signals_.position.valid() || !signals_.command.valid())
    throw std::invalid_argument(
        "StabilityMonitors: the force, position and command signals are required");
  // The c_h law is a reading, not a variant: the report names the variants besides it.
  {
    std::unique_ptr<RigConfig> paper_sign = config.Clone();
    paper_sign->loop.law_options.c_h_law = control::CHatLaw::kPaper;
    robust_variants_ = paper_sign->ModifiedLaws();
  }
  const control::IntentionLaw& law = config.law();
  if (!law.gamma_key.empty()) gamma_ = config.loop.laws.Number(law.gamma_key);
  // The rate laws' continuous gain (γ, or γ/dt per tick); the learning memory's λ = γ is per
  // sample in both readings.
  rate_gamma_ = config.loop.law_options.ContinuousGain(gamma_, dt_);
  const control::LawContext law_context = config.LawContextOf();
  force_ = analysis::PortReader<double>(signals_.force);
  position_ = ScalarSignalReader(signals_.position);
  command_ = analysis::PortReader<double>(signals_.command);
  if (signals_.intention.valid()) {
    intention_ = analysis::PortReader<double>(signals_.intention);
  } else {
    // The robot: no intention port. x_h(t) is the model's, the config's scenario at the loop's
    // time (the same source the simulated world is built with).
    systems::DiagramBuilder builder("model_intention");
    builder.ExportOutput(AddIntentionSource(builder, config.Intention()), "x_h");
    intention_model_ = builder.Build();
    intention_model_context_ = intention_model_->CreateDefaultContext();
    intention_model_reader_ =
        analysis::PortReader<double>(intention_model_->GetOutputPort<double>("x_h"));
  }
  const HumanSettings& h = config.loop.human;
  xi_[kPaper] = Eigen::Vector3d(h.c_h / k_h_, h.k1 / k_h_, h.k2 / k_h_);
  xi_[kCorrected] = Eigen::Vector3d(h.c_h / k_h_, -h.k1 / k_h_, -h.k2 / k_h_);
  c_ = 1.0 / k_h_;

  if (!signals_.estimate.valid()) {
    not_checked_ =
        "no estimator: the impedance (damping) baseline has no Lyapunov function in "
        "docs/equations.md §5";
  } else {
    estimate_ = analysis::PortReader<control::IntentionEstimate>(signals_.estimate);
    switch (law.theorem) {
      case control::LyapunovTheorem::kNone:
        not_checked_ = "the law '" + law.name + "' claims no Lyapunov function";
        break;
      case control::LyapunovTheorem::kTheorem1:
        law_ = Law::kAdaptive;
        break;
      case control::LyapunovTheorem::kTheorem2:
        law_ = Law::kLearning;
        learning_ = dynamic_cast<const control::LearningEstimator*>(signals_.estimator);
        learning_period_ = control::EffectiveLearningPeriod(law_context);
        memory_length_ = learning_ != nullptr
                             ? learning_->memory_length()
                             : static_cast<int>(std::lround(learning_period_ / dt_));
        window_ = std::make_unique<analysis::MovingWindowSum>(std::max(1, memory_length_));
        c_ = 1.0 / k_h_ + gamma_ / 2.0;
        break;
      case control::LyapunovTheorem::kTheorem3:
        network_ = dynamic_cast<const control::RbfEstimator*>(signals_.estimator);
        if (network_ == nullptr || !signals_.sampled_force.valid()) {
          not_checked_ =
              "Theorem 3 needs an RbfEstimator's weights and the sampled f, x, xdot; the "
              "estimator is another block";
        } else if (intention_model_) {
          not_checked_ =
              "Theorem 3's ideal weights w* are fitted over a first pass of the same run, which a "
              "run on the robot cannot repeat";
        } else {
          law_ = Law::kNetwork;
          weights_port_ = network_->get_weights_output();
          weights_ = analysis::PortReader<Eigen::VectorXd>(weights_port_);
          sf_ = analysis::PortReader<double>(signals_.sampled_force);
          sx_ = analysis::PortReader<double>(signals_.sampled_x);
          sxd_ = analysis::PortReader<double>(signals_.sampled_xdot);
          basis_.assign(static_cast<size_t>(network_->num_weights()), 0.0);
        }
        break;
    }
  }
  // Theorem 1 is stated for a constant intention (θ̇ = 0 in the derivative of V1): a
  // point-to-point intention that moves to its target (the wrist's minimum-jerk move) is judged
  // once it has arrived. During the move dV1/dt has the extra term −θ̃ᵀθ̇/γ, which no
  // inequality of (28) bounds (docs/stability_analysis.md, "The wrist in joint space").
  double intention_settles_at = 0.0;
  if (law_ == Law::kAdaptive) {
    const IntentionSpec spec = config.Intention();
    if (spec.kind == IntentionSpec::Kind::kMinimumJerk) intention_settles_at = spec.t1;
  }
  const char* equation =
      law_ == Law::kLearning ? "(36)" : (law_ == Law::kNetwork ? "(40)" : "(28)");
  const char* theorem =
      law_ == Law::kLearning ? "Theorem 2" : (law_ == Law::kNetwork ? "Theorem 3" : "Theorem 1");
  for (int r = 0; r < 2; ++r)
    for (int f = 0; f < 2; ++f) {
      analysis::DissipationCheck::Options o;
      o.name = std::string(theorem) + " " + equation + ", " + kReadingName[r] + " reading" +
               (f == kLemma2 ? ", Lemma 2 form" : "");
      o.relative_tolerance = settings_.tolerance;
      o.absolute_tolerance = 1e-15;
      if (law_ == Law::kLearning) o.start_time = learning_period_ - 0.5 * dt_;
      if (law_ == Law::kAdaptive && intention_settles_at > 0.0)
        o.start_time = intention_settles_at - 0.5 * dt_;
      checks_.emplace_back(o);
    }
}

StabilityMonitors::~StabilityMonitors() = default;

void StabilityMonitors::Bind(const systems::Context& context) {
  if (learning_ != nullptr) {
    const int leaf = context.flat().LeafIndexOf(*learning_);
    if (leaf < 0)
      throw std::invalid_argument(
          "StabilityMonitors: the learning estimator is not in the diagram");
    memory_begin_ = context.leaf_data(leaf).xd_begin + control::LearningEstimator::kMemoryBegin;
  }
}

StabilityMonitors::Integrals StabilityMonitors::Sample(const systems::Context& context) {
  const double f = force_.Read(context);
  const double e = position_.Read(context) - command_.Read(context);
  return {f * f, e * f, std::abs(e * f), e * e};
}

int StabilityMonitors::BasisValues(const systems::Context& context, double* s) {
  const int constant = network_->network().constant_basis ? 1 : 0;
  if (constant) s[0] = 1.0;
  network_->EvaluateBasis(sf_.Read(context), sx_.Read(context), sxd_.Read(context), s + constant);
  return network_->num_weights();
}

void StabilityMonitors::Start(double t0, double t_final) {
  t_final_ = t_final;
  tail_start_ = t0 + 0.75 * (t_final - t0);
}

bool StabilityMonitors::NeedsFirstPass() const { return law_ == Law::kNetwork && !fit_.fitted; }

void StabilityMonitors::FirstPassSample(const systems::Context& c) {
  if (law_ != Law::kNetwork) return;
  if (!fit_accumulator_)
    fit_accumulator_ = std::make_unique<analysis::LeastSquaresAccumulator>(network_->num_weights());
  const double t = c.time();
  if (!c.EventsDoneAt(t)) return;
  const long k = std::lround(t / dt_);
  if (k <= fit_last_tick_) return;
  fit_last_tick_ = k;
  const int p = BasisValues(c, basis_.data());
  fit_accumulator_->Add(std::span<const double>(basis_.data(), static_cast<size_t>(p)),
                        intention_.Read(c));
}

void StabilityMonitors::FinishFirstPass() {
  // The readers were bound to the first pass's context: rebind on the next call.
  for (auto* reader : {&force_, &command_, &intention_, &sf_, &sx_, &sxd_}) reader->Unbind();
  position_.Unbind();
  estimate_.Unbind();
  weights_.Unbind();
  if (law_ != Law::kNetwork) return;
  fit_.epsilon = network_->network().epsilon;
  fit_.weights = network_->num_weights();
  fit_.samples = fit_accumulator_ ? fit_accumulator_->num_samples() : 0;
  if (fit_.samples == 0) {
    law_ = Law::kNone;
    not_checked_ = "the first pass that fits Theorem 3's ideal weights saw no tick";
    return;
  }
  const analysis::LeastSquaresAccumulator::Fit solved = fit_accumulator_->Solve();
  ideal_weights_ = solved.weights;
  fit_.fitted = true;
  fit_.target_rms = solved.target_rms;
  fit_.ideal_weights.assign(ideal_weights_.data(), ideal_weights_.data() + ideal_weights_.size());
  fit_accumulator_.reset();
}

void StabilityMonitors::AttachTo(systems::Simulator& simulator, double t_final) {
  Start(simulator.context().time(), t_final);
  if (NeedsFirstPass()) {
    // The same run from the same initial context: deterministic, so the fit is over exactly the
    // network inputs the monitored run will see.
    systems::SimulatorConfig sim_config;
    sim_config.integrator = integrator_;
    sim_config.settings = integrator_settings_;
    systems::Simulator pass(*diagram_, simulator.context().Clone(), sim_config);
    pass.AddMonitor([this](const systems::Context& c) {
      FirstPassSample(c);
      return systems::MonitorDecision::Continue();
    });
    pass.AdvanceTo(t_final);
    FinishFirstPass();
  }
  simulator.AddMonitor([this](const systems::Context& c) { return (*this)(c); });
}

double StabilityMonitors::Intention(const systems::Context& context) {
  if (!intention_model_) return intention_.Read(context);
  intention_model_context_->SetTime(context.time());
  intention_model_context_->EvalOutputs();
  return intention_model_reader_.Read(*intention_model_context_);
}

double StabilityMonitors::Lyapunov(const systems::Context& context, int reading) {
  const control::IntentionEstimate& e = estimate_.Read(context);
  const Eigen::Vector3d xi_hat(e.c_h_hat, e.k1_hat, e.k2_hat);
  const double u = (xi_hat - xi_[reading]).squaredNorm();
  switch (law_) {
    case Law::kAdaptive: {
      const double dx = e.x_h_hat - Intention(context);
      return (dx * dx + u) / (2.0 * rate_gamma_);
    }
    case Law::kLearning:
      return u / (2.0 * rate_gamma_) + dt_ / (2.0 * gamma_) * window_->Sum();
    case Law::kNetwork: {
      const Eigen::VectorXd& w = weights_.Read(context);
      return ((w - ideal_weights_).squaredNorm() + u) / (2.0 * rate_gamma_);
    }
    case Law::kNone:
      break;
  }
  return 0.0;
}

void StabilityMonitors::Tick(const systems::Context& context, long k) {
  const double t = context.time();
  const Integrals d{total_.f2 - at_tick_.f2, total_.ef - at_tick_.ef,
                    total_.abs_ef - at_tick_.abs_ef, total_.e2 - at_tick_.e2};
  const bool first = last_tick_ < 0;
  const double t_before = first ? t : static_cast<double>(last_tick_) * dt_;
  at_tick_ = total_;
  ++ticks_;
  if (law_ != Law::kNone) {
    for (int r = 0; r < 2; ++r) {
      const double v = Lyapunov(context, r);
      for (int f = 0; f < 2; ++f) {
        analysis::DissipationCheck& check = checks_[CheckIndex(r, f)];
        if (first) {
          check.Start(t, v);
          continue;
        }
        const double supply = -c_ * d.f2 + (f == kLemma2 ? d.ef : 0.0);
        const double abs_supply = c_ * d.f2 + (f == kLemma2 ? d.abs_ef : 0.0);
        const bool ok = check.Add(t, v, supply, abs_supply);
        if (!ok && r == kCorrected && f == kLemma2 && settings_.stop && !stopped_) {
          stopped_ = true;
          const auto& in = check.first_violation();
          stop_reason_ = "Lyapunov monitor '" + check.options().name + "' broken on [" +
                         Num(in.t_begin) + ", " + Num(in.t_end) + "] s: V went from " +
                         Num(in.v_begin) + " to " + Num(in.v_end) + ", allowed change " +
                         Num(in.supply) + " (margin " + Num(in.margin) + ")";
        }
      }
    }
    if (law_ == Law::kLearning) {
      const double law_value = learning_ != nullptr
                                   ? context.discrete_state()[memory_begin_ + k % memory_length_]
                                   : estimate_.Read(context).x_h_hat;
      const double x_tilde = law_value - Intention(context);
      window_->Push(x_tilde * x_tilde);
    }
    if (law_ == Law::kNetwork) {
      const int p = BasisValues(context, basis_.data());
      double fitted = 0.0;
      for (int i = 0; i < p; ++i) fitted += ideal_weights_[i] * basis_[i];
      const double r = Intention(context) - fitted;
      residual_max_ = std::max(residual_max_, std::abs(r));
      residual_sq_ += r * r;
      ++residual_n_;
    }
  }
  if (!first && t_before >= tail_start_ - 0.5 * dt_) {
    tail_f2_ += d.f2;
    tail_e2_ += d.e2;
    tail_time_ += t - t_before;
  }
  e_max_ = std::max(e_max_, std::abs(position_.Read(context) - command_.Read(context)));
  if (estimate_.valid()) {
    estimate_final_ = estimate_.Read(context);
    if (!have_estimate_) estimate_initial_ = estimate_final_;
    have_estimate_ = true;
  }
  if (k % kStateScanTicks == 0) {
    const Eigen::VectorXd& xc = context.continuous_state();
    const Eigen::VectorXd& xd = context.discrete_state();
    for (int i = 0; i < xc.size(); ++i)
      if (!(std::abs(xc[i]) <= max_abs_state_)) {
        max_abs_state_ = std::abs(xc[i]);
        max_state_index_ = i;
      }
    for (int i = 0; i < xd.size(); ++i)
      if (!(std::abs(xd[i]) <= max_abs_state_)) {
        max_abs_state_ = std::abs(xd[i]);
        max_state_index_ = static_cast<int>(xc.size()) + i;
      }
  }
  last_tick_ = k;
}

systems::MonitorDecision StabilityMonitors::operator()(const systems::Context& context) {
  if (stopped_) return systems::MonitorDecision::Stop(stop_reason_);
  if (!primed_) Bind(context);
  const double t = context.time();
  const Integrals w = Sample(context);
  if (!primed_) {
    primed_ = true;
    t_prev_ = t;
    w_prev_ = w;
  } else if (t > t_prev_) {
    const double h = t - t_prev_;
    if (signals_.held_signals) {
      total_.f2 += h * w_prev_.f2;
      total_.ef += h * w_prev_.ef;
      total_.abs_ef += h * w_prev_.abs_ef;
      total_.e2 += h * w_prev_.e2;
    } else {
      total_.f2 += 0.5 * h * (w_prev_.f2 + w.f2);
      total_.ef += 0.5 * h * (w_prev_.ef + w.ef);
      total_.abs_ef += 0.5 * h * (w_prev_.abs_ef + w.abs_ef);
      total_.e2 += 0.5 * h * (w_prev_.e2 + w.e2);
    }
    t_prev_ = t;
  }
  w_prev_ = w;  // at an event instant the post-event value holds from here on
  if (context.EventsDoneAt(t)) {
    const long k = std::lround(t / dt_);
    if (k > last_tick_ && std::abs(t - static_cast<double>(k) * dt_) <= 1e-6 * dt_)
      Tick(context, k);
  }
  return stopped_ ? systems::MonitorDecision::Stop(stop_reason_)
                  : systems::MonitorDecision::Continue();
}

StabilityMonitors::Watch StabilityMonitors::Current() const {
  Watch w;
  if (law_ == Law::kNone || checks_.empty()) return w;
  const analysis::DissipationCheck& check = checks_[CheckIndex(kCorrected, kLemma2)];
  if (!check.started()) return w;
  w.valid = true;
  w.t = check.last_time();
  w.v = check.last_value();
  w.bound = check.initial_value() + check.supply_integral();
  return w;
}

StabilityReport StabilityMonitors::Report() const {
  StabilityReport r;
  r.checked = true;
  r.tick = dt_;
  r.ticks = ticks_;
  r.c_h_law = c_h_law_;
  r.gamma_reading = gamma_reading_;
  r.robust_variants = robust_variants_;
  r.signals = signals_.held_signals ? "sampled" : (intention_model_ ? "ticks" : "continuous");
  r.not_checked = not_checked_;
  if (intention_model_) {
    r.measured_basis = "measured";
    r.model_basis = "model";
    r.basis_note =
        "on the robot the interaction force (the wrist's torque) is measured and the intention is "
        "unknown: f, e = x - "
        "x_d, their integrals, e -> 0, f -> 0, the states and the estimates are as measured; V, "
        "its inequalities and the L2 budget use the model's intention x_h(t) and human "
        "parameters (c_h, k1, k2, k_h of the config), so they hold for the robot only as far as "
        "the model describes its human";
  }
  switch (law_) {
    case Law::kAdaptive:
      r.theorem = "Theorem 1";
      r.lyapunov_function =
          "V1 = |theta_hat - theta|^2 / (2 gamma), theta = [x_h, c_h/k_h, s k1/k_h, s k2/k_h]";
      break;
    case Law::kLearning:
      r.theorem = "Theorem 2";
      r.lyapunov_function =
          "V2 = |xi_hat - xi|^2 / (2 gamma) + (1/(2 lambda)) int_{t-T}^t (x_h_hat - x_h)^2, "
          "xi = [c_h/k_h, s k1/k_h, s k2/k_h], lambda = gamma";
      break;
    case Law::kNetwork:
      r.theorem = "Theorem 3";
      r.lyapunov_function =
          "V3 = (|w_hat - w*|^2 + |xi_hat - xi|^2) / (2 gamma), w* fitted to x_h by least "
          "squares, xi = [c_h/k_h, s k1/k_h, s k2/k_h]";
      break;
    case Law::kNone:
      break;
  }
  if (law_ != Law::kNone) {
    const char* equation =
        law_ == Law::kLearning ? "(36)" : (law_ == Law::kNetwork ? "(40)" : "(28)");
    const std::string v = law_ == Law::kLearning ? "V2" : (law_ == Law::kNetwork ? "V3" : "V1");
    const std::string c = law_ == Law::kLearning ? "(1/k_h + lambda/2)" : "(1/k_h)";
    for (int rd = 0; rd < 2; ++rd)
      for (int f = 0; f < 2; ++f) {
        const analysis::DissipationCheck& check = checks_[CheckIndex(rd, f)];
        StabilityReport::Inequality in;
        in.name = check.options().name;
        in.equation = equation;
        in.reading = kReadingName[rd];
        in.form = kFormName[f];
        in.statement = v + "(t_k+1) - " + v + "(t_k) <= " +
                       (f == kLemma2 ? "int (-" + c + " f^2 + e f) dt" : "-" + c + " int f^2 dt") +
                       " + tol on every tick interval" +
                       (law_ == Law::kLearning ? " from t = T" : "") +
                       (rd == kCorrected ? " (true k-parameters -k1/k_h, -k2/k_h)"
                                         : " (true k-parameters +k1/k_h, +k2/k_h)");
        in.c = c_;
        in.start_time = check.initial_time();
        if (check.started()) {
          in.v_initial = check.initial_value();
          in.v_final = check.last_value();
        }
        in.intervals = check.intervals();
        in.violations = check.violations();
        if (check.intervals() > 0) {
          const auto& w = check.worst();
          in.worst_margin = w.margin;
          in.worst_t_begin = w.t_begin;
          in.worst_t_end = w.t_end;
          in.worst_v_begin = w.v_begin;
          in.worst_v_end = w.v_end;
          in.worst_supply = w.supply;
          in.summed_excess = check.summed_excess();
          in.required_decrease = check.required_decrease();
          in.cumulative_margin = check.cumulative_margin();
          in.worst_cumulative_margin = check.worst_cumulative_margin();
          in.worst_cumulative_time = check.worst_cumulative_time();
        }
        if (check.violations() > 0) in.first_violation_time = check.first_violation().t_begin;
        in.t = check.recorded_times();
        in.v = check.recorded_values();
        in.bound = check.recorded_bounds();
        r.inequalities.push_back(std::move(in));
      }
    for (int rd = 0; rd < 2; ++rd) {
      const analysis::DissipationCheck& plain = checks_[CheckIndex(rd, kPlain)];
      StabilityReport::L2Budget b;
      b.reading = kReadingName[rd];
      b.integral = plain.required_decrease() / c_;  // Σ c ∫ f² over the checked intervals
      b.bound = plain.started() ? plain.initial_value() / c_ : StabilityReport::kNaN;
      r.l2_budgets.push_back(b);
    }
  }
  const double run_time = ticks_ > 1 ? static_cast<double>(last_tick_) * dt_ : 0.0;
  if (ticks_ > 1) {
    r.e_l2_squared = total_.e2;
    r.e_rms = std::sqrt(total_.e2 / std::max(run_time, 1e-300));
    r.e_max = e_max_;
  }
  if (tail_time_ > 0) {
    r.f_tail_rms = std::sqrt(tail_f2_ / tail_time_);
    r.e_tail_rms = std::sqrt(tail_e2_ / tail_time_);
    r.f_tail_start = tail_start_;
  }
  r.e_decays = r.e_tail_rms < 1e-6 || r.e_tail_rms < 0.1 * r.e_rms;
  r.converged_rms = settings_.converged_rms;
  r.f_converges = r.f_tail_rms < r.converged_rms;
  r.state_bound = settings_.state_bound;
  r.max_abs_state = max_abs_state_;
  r.states_bounded = max_abs_state_ < r.state_bound;
  if (max_state_index_ >= 0) {
    const std::vector<std::string> names = diagram_->CreateDefaultContext()->DynamicStateNames();
    if (max_state_index_ < static_cast<int>(names.size()))
      r.max_state_name = names[max_state_index_];
  }
  r.fit = fit_;
  if (have_estimate_)
    for (const auto& [to, e] : {std::pair{&r.estimate_initial, &estimate_initial_},
                                std::pair{&r.estimate_final, &estimate_final_}})
      *to = {e->x_h_hat, e->c_h_hat, e->k1_hat, e->k2_hat};
  if (fit_.fitted && residual_n_ > 0) {
    r.fit.residual_max = residual_max_;
    r.fit.residual_rms = std::sqrt(residual_sq_ / static_cast<double>(residual_n_));
  }
  r.stopped = stopped_;
  r.stop_reason = stop_reason_;
  return r;
}

std::unique_ptr<StabilityMonitors> MakeStabilityMonitors(const ClosedLoop& loop,
                                                         const RigConfig& config) {
  if (!config.loop.monitors.lyapunov) return nullptr;
  return std::make_unique<StabilityMonitors>(*loop.diagram, loop.signals, config);
}

}  // namespace forcesync::diagrams
