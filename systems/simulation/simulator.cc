#include "systems/simulation/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <new>
#include <sstream>

#include "systems/framework/flat_system.h"
#include "systems/framework/leaf_system.h"
#include "systems/framework/non_finite_origin.h"
#include "systems/framework/schedule.h"

namespace forcesync::systems {
namespace {

/// Thrown from inside the right-hand side when a derivative is not finite; carries the diagnosis.
struct NonFiniteError {
  double time;
  std::string block;
  std::string port;
};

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

}  // namespace

/// The diagram as an ODE: copies x into the context, evaluates what derivatives read, asks every
/// block with continuous state for its derivatives.
class Simulator::Rhs final : public OdeRhs {
 public:
  Rhs(Context* context, bool check) : context_(context), check_(check) {
    const FlatSystem& flat = context->flat();
    n_ = flat.num_continuous_states();
    for (int l : flat.continuous_leaves()) {
      const FlatSystem::Leaf& leaf = flat.leaves()[l];
      leaves_.push_back({leaf.system, leaf.xc_begin, leaf.xc_size});
    }
  }
  void operator()(double t, const double* x, double* xdot) override {
    Context& c = *context_;
    c.SetTime(t);
    std::memcpy(c.mutable_continuous_state().data(), x, sizeof(double) * n_);
    c.EvalDerivativeInputs();
    for (const ContinuousLeaf& leaf : leaves_)
      leaf.system->DoCalcTimeDerivatives(c, std::span<double>(xdot + leaf.begin, leaf.size));
    if (!check_) return;
    // x·0 is 0 (or −0) for a finite x and NaN for NaN or ±Inf: one sum and one comparison instead
    // of a classified test per component (the loop vectorises; no fast-math here to fold it).
    double probe = 0.0;
    for (int i = 0; i < n_; ++i) probe += xdot[i] * 0.0;
    if (probe != 0.0) Diagnose(t, xdot);
  }

 private:
  [[noreturn]] void Diagnose(double t, const double* xdot) const {
    const Context& c = *context_;
    c.EvalContinuousOutputs();
    const FlatSystem& flat = c.flat();
    const int bad = FindNonFiniteOrigin(c);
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
  struct ContinuousLeaf {
    const LeafSystem* system;
    int begin, size;  // its slice of the continuous state
  };
  Context* context_;
  bool check_;
  int n_ = 0;
  std::vector<ContinuousLeaf> leaves_;  // the blocks with continuous state, resolved once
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
  events_ = std::make_unique<EventExecutor>(context_.get(), config_.check_finite);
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
  // The first instant at or after t0 — after t0 if the context marks it done (a second
  // Initialize() in the middle of a run, or a restored snapshot, must not repeat its events or
  // rows).
  const bool done = context_->EventsDoneAt(t0);
  events_->Reset();
  next_log_k_.clear();
  for (Logger* logger : loggers_) {
    logger->Bind(*context_);
    next_log_k_.push_back(FirstScheduledIndex(0.0, logger->period(), t0, done));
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
  initialized_ = true;
}

void Simulator::ResetTo(const Context& snapshot) {
  context_->SetFrom(snapshot);
  Initialize();
}

void Simulator::SetContextFromIntegrator() {
  if (!integrator_) return;
  context_->SetTime(integrator_->time());
  const int n = context_->flat().num_continuous_states();
  // After a step the context usually holds this state already (the step's last evaluation was
  // there): left untouched, it keeps its serial, and the blocks' caches of it stay valid.
  const size_t bytes = sizeof(double) * static_cast<size_t>(n);
  if (std::memcmp(context_->continuous_state().data(), integrator_->state(), bytes) == 0) return;
  std::memcpy(context_->mutable_continuous_state().data(), integrator_->state(), bytes);
}

void Simulator::SyncStats() {
  if (!integrator_) return;
  stats_.steps = base_steps_ + integrator_->stats().steps;
  stats_.rhs_evaluations = base_rhs_ + integrator_->stats().rhs_evaluations;
  stats_.integrator_restarts = base_restarts_ + integrator_->stats().restarts;
}

bool Simulator::ProcessEvents(double t, SimulationStatus* status) {
  // Between its instants the Simulator changes only time and continuous state, and every
  // instant (and Initialize, and the start of every AdvanceTo) leaves all outputs current.
  const EventStatus result = events_->RunEvents(t, EventExecutor::Changed::kTimeAndContinuousState);
  stats_.events = events_->events();
  stats_.discrete_updates = events_->updates();
  stats_.publishes = events_->publishes();
  if (!result.ok) {
    *status = NonFiniteStatus(t, result.block, result.port);
    return false;
  }
  if (integrator_) integrator_->Reinitialize(t, context_->continuous_state().data());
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
  const int origin = FindNonFiniteOrigin(*context_);
  const OutputPortBase& port =
      origin >= 0 ? *context_->flat().outputs()[origin] : loggers_[logger]->PortOfColumn(column);
  *status = NonFiniteStatus(t, port.system().path(), port.name());
  return false;
}

bool Simulator::LogDue(double t, bool outputs_current, SimulationStatus* status) {
  for (size_t i = 0; i < loggers_.size(); ++i) {
    Logger& logger = *loggers_[i];
    if (!SameInstant(static_cast<double>(next_log_k_[i]) * logger.period(), t)) continue;
    if (!outputs_current) context_->EvalContinuousOutputs();
    outputs_current = true;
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

SimulationStatus Simulator::AdvanceTo(double t_final) { return Advance(t_final, true); }

SimulationStatus Simulator::AdvancePendingTo(double t_final) { return Advance(t_final, false); }

SimulationStatus Simulator::Advance(double t_final, bool run_final_events) {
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
      if (!run_final_events && t >= t_final) break;
      if (!context_->EventsDoneAt(t)) {
        const bool events = events_->HasEventsAt(t);
        if (events && !ProcessEvents(t, &status)) return finish(status);
        if (!LogDue(t, events, &status)) return finish(status);
        context_->MarkEventsDone(t);
      }
      if (t >= t_final) break;
      if (StopRequested()) {
        status.outcome = SimulationStatus::Outcome::kInterrupted;
        status.time = t;
        status.message = "interrupted at t = " + FormatTime(t) + " s (stop requested)";
        return finish(status);
      }
      const double target = std::min(events_->NextEventTime(), t_final);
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
        // A stop waits for the next event instant (a tick), unless no event comes before the end.
        if (StopRequested() && !(events_->NextEventTime() <= t_final)) {
          status.outcome = SimulationStatus::Outcome::kInterrupted;
          status.time = context_->time();
          status.message =
              "interrupted at t = " + FormatTime(context_->time()) + " s (stop requested)";
          return finish(status);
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
  } catch (const std::bad_alloc&) {
    SetContextFromIntegrator();
    status.outcome = SimulationStatus::Outcome::kOutOfMemory;
    status.time = context_->time();
    status.message = "out of memory at t = " + FormatTime(context_->time()) +
                     " s (an allocation failed; what was logged so far is kept)";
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
