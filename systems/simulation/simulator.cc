#include "systems/simulation/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>

#include "systems/framework/flat_system.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::systems {
namespace {

/// Thrown from inside the right-hand side when a derivative is not finite; carries the diagnosis.
struct NonFiniteError {
  double time;
  std::string block;
  std::string port;
};

std::string FormatTime(double t) {
  std::ostringstream s;
  s.precision(9);
  s << t;
  return s.str();
}

/// Two scheduled instants computed by different rates (offset + k·period) can differ by a few ulps
/// where they mean the same time; they are one instant if within this relative distance.
bool SameInstant(double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b)) return a == b;
  return std::abs(a - b) <= 1e-12 * std::max(1.0, std::max(std::abs(a), std::abs(b)));
}

SimulationStatus NonFiniteStatus(double t, std::string block, std::string port) {
  SimulationStatus s;
  s.outcome = SimulationStatus::Outcome::kNonFinite;
  s.time = t;
  const bool is_port = port != "derivatives" && port != "discrete state";
  s.message = "non-finite value (NaN or Inf) at t = " + FormatTime(t) + " s in block '" + block +
              "', " + (is_port ? "port '" + port + "'" : port);
  s.block = std::move(block);
  s.port = std::move(port);
  return s;
}

bool SliceIsFinite(const Eigen::VectorXd& v, int begin, int size) {
  for (int i = begin; i < begin + size; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

/// The output port where a non-finite value originates, or −1: the first (in evaluation order)
/// non-finite output whose block has finite state and finite direct-feedthrough inputs; failing
/// that, the first non-finite output.
int FirstNonFiniteOutput(const Context& context) {
  const FlatSystem& flat = context.flat();
  int first = -1;
  for (int i : flat.eval_order()) {
    if (context.output_value(i).AllFinite()) continue;
    if (first < 0) first = i;
    const OutputPortBase& port = *flat.outputs()[i];
    const int leaf_index = flat.LeafIndexOf(port.system());
    const FlatSystem::Leaf& leaf = flat.leaves()[leaf_index];
    bool origin = SliceIsFinite(context.continuous_state(), leaf.xc_begin, leaf.xc_size) &&
                  SliceIsFinite(context.discrete_state(), leaf.xd_begin, leaf.xd_size);
    const auto& inputs = context.leaf_data(leaf_index).inputs;
    for (size_t k = 0; origin && k < inputs.size(); ++k)
      if (port.feedthrough().Reads(static_cast<int>(k)) && !inputs[k]->AllFinite()) origin = false;
    if (origin) return i;
  }
  return first;
}

}  // namespace

/// The diagram as an ODE: copies x into the context, evaluates what derivatives read, asks every
/// block with continuous state for its derivatives.
class Simulator::Rhs final : public OdeRhs {
 public:
  Rhs(Context* context, bool check) : context_(context), check_(check) {}
  void operator()(double t, const double* x, double* xdot) override {
    Context& c = *context_;
    const FlatSystem& flat = c.flat();
    c.SetTime(t);
    const int n = flat.num_continuous_states();
    std::memcpy(c.mutable_continuous_state().data(), x, sizeof(double) * n);
    c.EvalDerivativeInputs();
    for (int l : flat.continuous_leaves()) {
      const FlatSystem::Leaf& leaf = flat.leaves()[l];
      leaf.system->DoCalcTimeDerivatives(c, std::span<double>(xdot + leaf.xc_begin, leaf.xc_size));
    }
    if (!check_) return;
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(xdot[i])) Diagnose(t, xdot);
  }

 private:
  [[noreturn]] void Diagnose(double t, const double* xdot) const {
    const Context& c = *context_;
    c.EvalContinuousOutputs();
    const FlatSystem& flat = c.flat();
    const int bad = FirstNonFiniteOutput(c);
    if (bad >= 0) {
      const OutputPortBase& port = *flat.outputs()[bad];
      throw NonFiniteError{t, port.system().path(), port.name()};
    }
    for (int l : flat.continuous_leaves()) {
      const FlatSystem::Leaf& leaf = flat.leaves()[l];
      for (int k = 0; k < leaf.xc_size; ++k)
        if (!std::isfinite(xdot[leaf.xc_begin + k]))
          throw NonFiniteError{t, leaf.system->path(), "derivatives"};
    }
    throw NonFiniteError{t, flat.root().name(), "derivatives"};
  }
  Context* context_;
  bool check_;
};

Simulator::Simulator(const System& system, SimulatorConfig config)
    : Simulator(system, system.CreateDefaultContext(), std::move(config)) {}

Simulator::Simulator(const System& system, std::unique_ptr<Context> context, SimulatorConfig config)
    : system_(system), context_(std::move(context)), config_(std::move(config)) {
  if (!context_) throw DiagramError("Simulator: null context");
  if (&context_->flat().root() != &system_)
    throw DiagramError("Simulator: the context was made by '" + context_->flat().root().name() +
                       "', not by '" + system_.name() + "'");
  config_.settings.Validate();
  rhs_ = std::make_unique<Rhs>(context_.get(), config_.check_finite);
  due_.reserve(context_->flat().updates().size());
}

Simulator::~Simulator() = default;

void Simulator::AddMonitor(Monitor monitor) { monitors_.push_back(std::move(monitor)); }

void Simulator::AddLogger(Logger* logger) {
  logger->Bind(*context_);
  loggers_.push_back(logger);
  initialized_ = false;
}

void Simulator::Initialize() {
  const FlatSystem& flat = context_->flat();
  const double t0 = context_->time();
  next_group_k_.clear();
  // The first instant at or after t0 — after t0 if this instant was already handled (a second
  // Initialize() in the middle of a run must not repeat its events or rows).
  const bool handled = t0 == handled_time_;
  auto first_k = [&](double offset, double period) {
    long k = t0 <= offset ? 0 : static_cast<long>(std::ceil((t0 - offset) / period));
    while (k > 0 && offset + static_cast<double>(k - 1) * period >= t0) --k;
    while (offset + static_cast<double>(k) * period < t0 &&
           !SameInstant(offset + static_cast<double>(k) * period, t0))
      ++k;
    if (handled && SameInstant(offset + static_cast<double>(k) * period, t0)) ++k;
    return k;
  };
  for (const auto& g : flat.event_groups()) next_group_k_.push_back(first_k(g.offset, g.period));
  next_log_k_.clear();
  for (Logger* logger : loggers_) {
    logger->Bind(*context_);
    next_log_k_.push_back(first_k(0.0, logger->period()));
  }
  context_->EvalOutputs();
  const int n = flat.num_continuous_states();
  if (n > 0) {
    if (integrator_) {
      base_steps_ += integrator_->stats().steps;
      base_rhs_ += integrator_->stats().rhs_evaluations;
      base_restarts_ += integrator_->stats().restarts;
    }
    integrator_ = MakeIntegrator(config_.integrator, config_.settings);
    integrator_->Initialize(n, t0, context_->continuous_state().data(), rhs_.get());
  }
  scratch_.assign(std::max(n, 1), 0.0);
  initialized_ = true;
}

double Simulator::NextEventTime() const {
  double t = std::numeric_limits<double>::infinity();
  const auto& groups = context_->flat().event_groups();
  for (size_t g = 0; g < groups.size(); ++g)
    t = std::min(t, groups[g].offset + static_cast<double>(next_group_k_[g]) * groups[g].period);
  return t;
}

void Simulator::SetContextFromIntegrator() {
  if (!integrator_) return;
  context_->SetTime(integrator_->time());
  const int n = context_->flat().num_continuous_states();
  std::memcpy(context_->mutable_continuous_state().data(), integrator_->state(),
              sizeof(double) * n);
}

void Simulator::SyncStats() {
  if (!integrator_) return;
  stats_.steps = base_steps_ + integrator_->stats().steps;
  stats_.rhs_evaluations = base_rhs_ + integrator_->stats().rhs_evaluations;
  stats_.integrator_restarts = base_restarts_ + integrator_->stats().restarts;
}

bool Simulator::ProcessEvents(double t, SimulationStatus* status) {
  const FlatSystem& flat = context_->flat();
  const auto& groups = flat.event_groups();
  due_.clear();
  for (size_t g = 0; g < groups.size(); ++g) {
    if (!SameInstant(groups[g].offset + static_cast<double>(next_group_k_[g]) * groups[g].period,
                     t))
      continue;
    for (int u : groups[g].updates) due_.push_back(u);
    ++next_group_k_[g];
  }
  if (due_.empty()) return true;
  std::sort(due_.begin(), due_.end());
  Context& c = *context_;
  c.SetTime(t);
  c.EvalOutputs();
  const auto& ports = flat.outputs();
  for (int u : due_) {
    const FlatSystem::Update& update = flat.updates()[u];
    const FlatSystem::Leaf& leaf = flat.leaves()[update.leaf];
    std::span<double> state(c.mutable_discrete_state().data() + leaf.xd_begin, leaf.xd_size);
    leaf.system->periodic_updates()[update.event].update(c, state);
    for (int o : update.recompute) ports[o]->calc()(c, c.output_value(o));
    if (!config_.check_finite) continue;
    // The outputs show what the update produced; scanning the whole state (a learning memory holds
    // thousands of values) would cost more than the update itself.
    bool finite = true;
    for (size_t k = 0; finite && k < update.recompute.size(); ++k)
      finite = c.output_value(update.recompute[k]).AllFinite();
    if (!finite) {
      const int bad = FirstNonFiniteOutput(c);
      const bool own_state = bad < 0 || &ports[bad]->system() == leaf.system;
      *status = own_state && !SliceIsFinite(c.discrete_state(), leaf.xd_begin, leaf.xd_size)
                    ? NonFiniteStatus(t, leaf.system->path(), "discrete state")
                    : NonFiniteStatus(t, ports[bad]->system().path(), ports[bad]->name());
      return false;
    }
  }
  ++stats_.events;
  stats_.discrete_updates += static_cast<long>(due_.size());
  if (integrator_) integrator_->Reinitialize(t, c.continuous_state().data());
  return RunMonitors(status);
}

bool Simulator::RunMonitors(SimulationStatus* status) {
  for (const Monitor& m : monitors_) {
    MonitorDecision d = m(*context_);
    if (d.stop) {
      status->outcome = SimulationStatus::Outcome::kStoppedByMonitor;
      status->time = context_->time();
      status->message =
          "stopped by a monitor at t = " + FormatTime(context_->time()) + " s: " + d.reason;
      return false;
    }
  }
  return true;
}

bool Simulator::CheckRecorded(int logger, int column, double t, SimulationStatus* status) {
  if (column < 0 || !config_.check_finite) return true;
  loggers_[logger]->DropLastRow();
  // Name where the value originates, not the logged port it reached.
  const int origin = FirstNonFiniteOutput(*context_);
  const OutputPortBase& port =
      origin >= 0 ? *context_->flat().outputs()[origin] : loggers_[logger]->PortOfColumn(column);
  *status = NonFiniteStatus(t, port.system().path(), port.name());
  return false;
}

bool Simulator::LogDue(double t, SimulationStatus* status) {
  for (size_t i = 0; i < loggers_.size(); ++i) {
    Logger& logger = *loggers_[i];
    if (!SameInstant(static_cast<double>(next_log_k_[i]) * logger.period(), t)) continue;
    context_->EvalContinuousOutputs();
    const int bad = logger.Record(*context_, t);
    ++next_log_k_[i];
    ++stats_.logged_rows;
    if (!CheckRecorded(static_cast<int>(i), bad, t, status)) return false;
  }
  return true;
}

bool Simulator::LogInside(double t_begin, double t_end, bool include_end, double target,
                          SimulationStatus* status) {
  // Records rows at log times in (t_begin, t_end) — or (t_begin, t_end] — from the integrator's
  // dense output. A log time at the event or final time is left to LogDue, after the events.
  for (size_t i = 0; i < loggers_.size(); ++i) {
    Logger& logger = *loggers_[i];
    while (true) {
      const double tl = static_cast<double>(next_log_k_[i]) * logger.period();
      if (!(tl > t_begin && (tl < t_end || (include_end && tl == t_end)))) break;
      if (SameInstant(tl, target)) break;  // at the event or final time: LogDue, after the events
      Context& c = *context_;
      if (integrator_) {
        integrator_->InterpolateState(tl, c.mutable_continuous_state().data());
      }
      c.SetTime(tl);
      c.EvalContinuousOutputs();
      const int bad = logger.Record(c, tl);
      ++next_log_k_[i];
      ++stats_.logged_rows;
      if (!CheckRecorded(static_cast<int>(i), bad, tl, status)) return false;
    }
  }
  return true;
}

SimulationStatus Simulator::AdvanceTo(double t_final) {
  const auto wall_start = std::chrono::steady_clock::now();
  SimulationStatus status;
  if (!(t_final >= context_->time()) || !std::isfinite(t_final))
    throw std::invalid_argument("Simulator::AdvanceTo: final time " + FormatTime(t_final) +
                                " s is not allowed; it must be finite and not before the current "
                                "time " +
                                FormatTime(context_->time()) +
                                " s (to run until a "
                                "monitor stops the run, give a large finite time)");
  auto finish = [&](SimulationStatus s) {
    // Between events only what the derivatives read is evaluated; leave every output current.
    try {
      context_->EvalOutputs();
    } catch (const std::exception&) {
      // The status already says why the run ended; outputs stay as they were.
    }
    SyncStats();
    stats_.wall_time +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    if (s.outcome == SimulationStatus::Outcome::kReachedEnd) s.time = context_->time();
    if (s.message.empty()) s.message = "reached t = " + FormatTime(s.time) + " s";
    return s;
  };
  try {
    if (!initialized_) {
      Initialize();
    } else {
      context_->EvalOutputs();  // inputs fixed or parameters set since the last call
    }
    for (Logger* logger : loggers_) {
      const double rows = (t_final - context_->time()) / logger->period();
      if (rows < 5e7) logger->Reserve(static_cast<int>(rows) + 2);  // else grow as needed
    }
    while (true) {
      const double t = context_->time();
      if (SameInstant(NextEventTime(), t) && !ProcessEvents(t, &status)) return finish(status);
      if (!LogDue(t, &status)) return finish(status);
      handled_time_ = t;
      if (t >= t_final) break;
      const double target = std::min(NextEventTime(), t_final);
      if (!integrator_) {
        if (!LogInside(t, target, false, target, &status)) return finish(status);
        context_->SetTime(target);
        continue;
      }
      while (integrator_->time() < target) {
        const double before = integrator_->time();
        const double reached = integrator_->Step(target);
        if (!LogInside(before, reached, reached < target, target, &status)) return finish(status);
        SetContextFromIntegrator();
        if (!monitors_.empty()) {
          context_->EvalContinuousOutputs();
          if (!RunMonitors(&status)) return finish(status);
        }
      }
      SetContextFromIntegrator();
      context_->SetTime(target);
    }
  } catch (const NonFiniteError& e) {
    SetContextFromIntegrator();
    return finish(NonFiniteStatus(e.time, e.block, e.port));
  } catch (const IntegratorError& e) {
    SetContextFromIntegrator();
    status.outcome = SimulationStatus::Outcome::kIntegratorFailure;
    status.time = context_->time();
    status.message = e.what();
    return finish(status);
  } catch (const std::exception& e) {
    SetContextFromIntegrator();
    status.outcome = SimulationStatus::Outcome::kBlockError;
    status.time = context_->time();
    status.message = "a block failed at t = " + FormatTime(context_->time()) + " s: " + e.what();
    return finish(status);
  }
  return finish(status);
}

}  // namespace forcesync::systems
