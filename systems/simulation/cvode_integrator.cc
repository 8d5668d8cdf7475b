#include "systems/simulation/cvode_integrator.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace forcesync::systems {

struct CvodeIntegrator::Impl {
  explicit Impl(IntegratorKind k, const IntegratorSettings& s) : kind(k), settings(s) {}
  ~Impl() { Free(); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void Free();
  bool initialized() const { return mem != nullptr; }
  void RequireInitialized(const char* function) const;
  // CVODE's counters since the last (re)initialisation (CVodeReInit zeroes them).
  IntegratorStats CountersSinceInit() const;
  // Builds the IntegratorError for a failed CVODE call.
  [[noreturn]] void Fail(const char* call, int flag, double t_stop) const;
  // For set-up calls: frees everything and throws if `flag` is not success.
  void CheckSetup(const char* call, int flag);
  void ClearMessage() { last_message[0] = '\0'; }

  // Calls the OdeRhs for CVODE: 0 on success, 1 (recoverable: CVODE retries with a smaller
  // step) if the derivative has a NaN or Inf, -1 (unrecoverable) if the OdeRhs threw.
  int Evaluate(double t, const double* y, double* ydot);
  static int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data);
  // Dense difference-quotient Jacobian, the algorithm of CVODE's cvLsDenseDQJac but on
  // preallocated vectors (CVODE's own allocates a vector header on every call).
  static int Jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix jacobian, void* user_data,
                      N_Vector tmp1, N_Vector tmp2, N_Vector tmp3);
  static void ErrHandler(int error_code, const char* module, const char* function, char* msg,
                         void* eh_data);

  const IntegratorKind kind;
  const IntegratorSettings settings;

  SUNContext context = nullptr;
  void* mem = nullptr;
  N_Vector work = nullptr;     // CVODE's yout; CVODE also uses it as workspace inside a step.
  N_Vector interp = nullptr;   // data-less vector pointed at the caller's buffer for CVodeGetDky.
  N_Vector weights = nullptr;  // CVODE's error weights, for the Jacobian (BDF only)
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  SUNNonlinearSolver nonlinear_solver = nullptr;

  int n = 0;
  OdeRhs* rhs = nullptr;
  std::vector<double> x;  // the accepted state; its buffer lives from Initialize to destruction
  double t = 0.0;

  long steps_since_init = 0;  // accepted steps since the last (re)initialisation
  bool called_since_init = false;
  double current_t_stop = std::numeric_limits<double>::quiet_NaN();
  long steps_towards_stop = 0;

  std::exception_ptr pending_exception;
  std::array<char, 512> last_message{};
  bool non_finite_seen = false;       // the OdeRhs returned NaN/Inf since the last Step() began
  double non_finite_t = 0.0;          // ... first at this time
  long jacobian_rhs_evaluations = 0;  // by Jacobian(); CVODE does not count them

  IntegratorStats before_reinit;  // counters of the segments before the last CVodeReInit
  long restarts = 0;
  mutable IntegratorStats stats;
};

void CvodeIntegrator::Impl::Free() {
  if (mem != nullptr) CVodeFree(&mem);
  if (linear_solver != nullptr) SUNLinSolFree(linear_solver);
  if (nonlinear_solver != nullptr) SUNNonlinSolFree(nonlinear_solver);
  if (matrix != nullptr) SUNMatDestroy(matrix);
  if (interp != nullptr) N_VDestroy(interp);
  if (weights != nullptr) N_VDestroy(weights);
  if (work != nullptr) N_VDestroy(work);
  if (context != nullptr) SUNContext_Free(&context);
  mem = nullptr;
  linear_solver = nullptr;
  nonlinear_solver = nullptr;
  matrix = nullptr;
  interp = nullptr;
  weights = nullptr;
  work = nullptr;
  context = nullptr;
}

void CvodeIntegrator::Impl::RequireInitialized(const char* function) const {
  if (!initialized()) {
    throw std::logic_error(std::string(IntegratorKindName(kind)) + ": " + function +
                           " called before Initialize()");
  }
}

int CvodeIntegrator::Impl::Evaluate(double t_eval, const double* y, double* ydot) {
  try {
    (*rhs)(t_eval, y, ydot);
  } catch (...) {
    // Exceptions must not unwind through CVODE's C frames: keep it, report an unrecoverable
    // failure (negative), rethrow from Step() once CVode() has returned.
    pending_exception = std::current_exception();
    return -1;
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(ydot[i])) {
      if (!non_finite_seen) non_finite_t = t_eval;
      non_finite_seen = true;
      return 1;
    }
  }
  return 0;
}

int CvodeIntegrator::Impl::Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  return static_cast<Impl*>(user_data)->Evaluate(t, N_VGetArrayPointer(y),
                                                 N_VGetArrayPointer(ydot));
}

int CvodeIntegrator::Impl::Jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix jacobian,
                                    void* user_data, N_Vector tmp1, N_Vector tmp2,
                                    N_Vector /*tmp3*/) {
  auto* self = static_cast<Impl*>(user_data);
  const int n = self->n;
  sunrealtype h = 0.0;
  if (CVodeGetErrWeights(self->mem, self->weights) != CV_SUCCESS) return -1;
  if (CVodeGetCurrentStep(self->mem, &h) != CV_SUCCESS) return -1;
  const double* weights = N_VGetArrayPointer(self->weights);
  const double* f0 = N_VGetArrayPointer(fy);
  double* y_perturbed = N_VGetArrayPointer(tmp1);
  double* f_perturbed = N_VGetArrayPointer(tmp2);
  std::copy(N_VGetArrayPointer(y), N_VGetArrayPointer(y) + n, y_perturbed);

  // Increments as in cvLsDenseDQJac: sqrt(uround) relative, bounded below via the weighted norm
  // of f so that a tiny state component still gets a meaningful increment.
  const double uround = std::numeric_limits<double>::epsilon();
  const double srur = std::sqrt(uround);
  const double f_norm = N_VWrmsNorm(fy, self->weights);
  const double min_increment = f_norm != 0.0 ? 1000.0 * std::abs(h) * uround * n * f_norm : 1.0;
  for (int j = 0; j < n; ++j) {
    const double y_j = y_perturbed[j];
    const double increment = std::max(srur * std::abs(y_j), min_increment / weights[j]);
    y_perturbed[j] = y_j + increment;
    ++self->jacobian_rhs_evaluations;
    const int flag = self->Evaluate(t, y_perturbed, f_perturbed);
    if (flag != 0) return flag;
    y_perturbed[j] = y_j;
    double* column = SUNDenseMatrix_Column(jacobian, j);
    const double inverse = 1.0 / increment;
    for (int i = 0; i < n; ++i) column[i] = (f_perturbed[i] - f0[i]) * inverse;
  }
  return 0;
}

void CvodeIntegrator::Impl::ErrHandler(int error_code, const char* module, const char* function,
                                       char* msg, void* eh_data) {
  if (error_code == CV_WARNING) return;  // warnings are not failures; keep the last error
  auto* self = static_cast<Impl*>(eh_data);
  // A fixed buffer: no allocation, even on the error path inside CVODE.
  std::snprintf(self->last_message.data(), self->last_message.size(), "%s %s: %s",
                module != nullptr ? module : "", function != nullptr ? function : "",
                msg != nullptr ? msg : "");
}

IntegratorStats CvodeIntegrator::Impl::CountersSinceInit() const {
  IntegratorStats current;
  long value = 0;
  if (CVodeGetNumSteps(mem, &value) == CV_SUCCESS) current.steps = value;
  if (CVodeGetNumRhsEvals(mem, &value) == CV_SUCCESS) current.rhs_evaluations = value;
  if (CVodeGetNumErrTestFails(mem, &value) == CV_SUCCESS) current.error_test_failures = value;
  // The linear solver's counters are reset when CVODE first steps after CVodeReInit; until
  // then they still hold the previous segment's counts, already in before_reinit. (Its count of
  // right-hand-side evaluations for difference quotients stays 0: Jacobian() does those, and
  // they are counted in jacobian_rhs_evaluations, which CVODE never resets.)
  if (linear_solver != nullptr && called_since_init) {
    if (CVodeGetNumJacEvals(mem, &value) == CV_SUCCESS) current.jacobian_evaluations = value;
    if (CVodeGetNumLinRhsEvals(mem, &value) == CV_SUCCESS) current.rhs_evaluations += value;
  }
  return current;
}

void CvodeIntegrator::Impl::Fail(const char* call, int flag, double t_stop) const {
  sunrealtype t_fail = t;
  if (mem != nullptr) CVodeGetCurrentTime(mem, &t_fail);
  std::ostringstream message;
  message.precision(17);
  message << IntegratorKindName(kind) << ": " << call << " failed at t = " << t_fail;
  if (!std::isnan(t_stop)) message << " (stepping towards t_stop = " << t_stop << ")";
  char* flag_name = CVodeGetReturnFlagName(flag);
  message << ": " << (flag_name != nullptr ? flag_name : "unknown flag") << " (" << flag << ")";
  std::free(flag_name);
  if (last_message[0] != '\0') message << ": " << last_message.data();
  if (non_finite_seen) {
    message << " (the right-hand side returned NaN or Inf at t = " << non_finite_t << ")";
  }
  throw IntegratorError(message.str());
}

void CvodeIntegrator::Impl::CheckSetup(const char* call, int flag) {
  if (flag == CV_SUCCESS) return;
  std::string message = std::string(IntegratorKindName(kind)) + ": " + call +
                        " failed during Initialize (flag " + std::to_string(flag) + ")";
  if (last_message[0] != '\0') message += std::string(": ") + last_message.data();
  Free();
  throw IntegratorError(message);
}

CvodeIntegrator::CvodeIntegrator(IntegratorKind kind, const IntegratorSettings& settings) {
  if (kind != IntegratorKind::kCvodeAdams && kind != IntegratorKind::kCvodeBdf) {
    throw std::invalid_argument("CvodeIntegrator: kind must be cvode-adams or cvode-bdf, not " +
                                std::string(IntegratorKindName(kind)));
  }
  settings.Validate();
  impl_ = std::make_unique<Impl>(kind, settings);
}

CvodeIntegrator::~CvodeIntegrator() = default;

IntegratorKind CvodeIntegrator::kind() const { return impl_->kind; }

void CvodeIntegrator::Initialize(int n, double t0, const double* x0, OdeRhs* rhs) {
  Impl& m = *impl_;
  const std::string name(IntegratorKindName(m.kind));
  if (n < 1)
    throw std::invalid_argument(name + ": Initialize: n = " + std::to_string(n) + " must be >= 1");
  if (x0 == nullptr || rhs == nullptr) {
    throw std::invalid_argument(name + ": Initialize: x0 and rhs must not be null");
  }
  if (!std::isfinite(t0)) throw std::invalid_argument(name + ": Initialize: t0 is not finite");
  const auto& atol_vector = m.settings.atol_vector;
  if (!atol_vector.empty() && atol_vector.size() != static_cast<std::size_t>(n)) {
    throw std::invalid_argument(
        name + ": IntegratorSettings: atol_vector has " + std::to_string(atol_vector.size()) +
        " entries; allowed: empty or " + std::to_string(n) + " (the state size)");
  }

  m.Free();
  m.ClearMessage();
  m.n = n;
  m.rhs = rhs;
  m.x.assign(x0, x0 + n);
  m.t = t0;

  m.CheckSetup("SUNContext_Create", SUNContext_Create(nullptr, &m.context));
  m.work = N_VNew_Serial(n, m.context);
  m.interp = N_VNewEmpty_Serial(n, m.context);
  if (m.work == nullptr || m.interp == nullptr) m.CheckSetup("N_VNew_Serial", -1);
  std::copy(x0, x0 + n, N_VGetArrayPointer(m.work));

  m.mem = CVodeCreate(m.kind == IntegratorKind::kCvodeAdams ? CV_ADAMS : CV_BDF, m.context);
  if (m.mem == nullptr) m.CheckSetup("CVodeCreate", -1);
  m.CheckSetup("CVodeSetErrHandlerFn", CVodeSetErrHandlerFn(m.mem, &Impl::ErrHandler, &m));
  m.CheckSetup("CVodeInit", CVodeInit(m.mem, &Impl::Rhs, t0, m.work));
  m.CheckSetup("CVodeSetUserData", CVodeSetUserData(m.mem, &m));

  if (atol_vector.empty()) {
    m.CheckSetup("CVodeSStolerances", CVodeSStolerances(m.mem, m.settings.rtol, m.settings.atol));
  } else {
    N_Vector atol = N_VNew_Serial(n, m.context);
    if (atol == nullptr) m.CheckSetup("N_VNew_Serial", -1);
    std::copy(atol_vector.begin(), atol_vector.end(), N_VGetArrayPointer(atol));
    const int flag = CVodeSVtolerances(m.mem, m.settings.rtol, atol);  // CVODE keeps a copy
    N_VDestroy(atol);
    m.CheckSetup("CVodeSVtolerances", flag);
  }

  if (m.kind == IntegratorKind::kCvodeAdams) {
    m.nonlinear_solver = SUNNonlinSol_FixedPoint(m.work, 0, m.context);
    if (m.nonlinear_solver == nullptr) m.CheckSetup("SUNNonlinSol_FixedPoint", -1);
    m.CheckSetup("CVodeSetNonlinearSolver", CVodeSetNonlinearSolver(m.mem, m.nonlinear_solver));
  } else {
    m.matrix = SUNDenseMatrix(n, n, m.context);
    if (m.matrix == nullptr) m.CheckSetup("SUNDenseMatrix", -1);
    m.linear_solver = SUNLinSol_Dense(m.work, m.matrix, m.context);
    if (m.linear_solver == nullptr) m.CheckSetup("SUNLinSol_Dense", -1);
    m.CheckSetup("CVodeSetLinearSolver", CVodeSetLinearSolver(m.mem, m.linear_solver, m.matrix));
    m.CheckSetup("CVodeSetJacFn", CVodeSetJacFn(m.mem, &Impl::Jacobian));
    m.weights = N_VNew_Serial(n, m.context);
    if (m.weights == nullptr) m.CheckSetup("N_VNew_Serial", -1);
  }

  if (std::isfinite(m.settings.max_step)) {
    m.CheckSetup("CVodeSetMaxStep", CVodeSetMaxStep(m.mem, m.settings.max_step));
  }
  if (m.settings.initial_step > 0.0) {
    m.CheckSetup("CVodeSetInitStep", CVodeSetInitStep(m.mem, m.settings.initial_step));
  }
  m.CheckSetup("CVodeSetMaxNumSteps", CVodeSetMaxNumSteps(m.mem, m.settings.max_steps));
  // "t + h == t" warnings would be formatted (and allocated) inside CVODE on every such step;
  // a step that is truly too small fails with an error anyway.
  m.CheckSetup("CVodeSetMaxHnilWarns", CVodeSetMaxHnilWarns(m.mem, -1));

  m.steps_since_init = 0;
  m.called_since_init = false;
  m.current_t_stop = std::numeric_limits<double>::quiet_NaN();
  m.steps_towards_stop = 0;
  m.pending_exception = nullptr;
  m.non_finite_seen = false;
  m.jacobian_rhs_evaluations = 0;
  m.before_reinit = IntegratorStats{};
  m.restarts = 0;
  m.stats = IntegratorStats{};
}

void CvodeIntegrator::Reinitialize(double t, const double* x) {
  Impl& m = *impl_;
  m.RequireInitialized("Reinitialize");
  if (!std::isfinite(t)) {
    throw std::invalid_argument(std::string(IntegratorKindName(m.kind)) +
                                ": Reinitialize: t is not finite");
  }
  // CVodeReInit zeroes CVODE's counters: bank them first.
  const IntegratorStats current = m.CountersSinceInit();
  m.before_reinit.steps += current.steps;
  m.before_reinit.rhs_evaluations += current.rhs_evaluations;
  m.before_reinit.error_test_failures += current.error_test_failures;
  m.before_reinit.jacobian_evaluations += current.jacobian_evaluations;

  std::copy(x, x + m.n, m.x.begin());
  std::copy(x, x + m.n, N_VGetArrayPointer(m.work));
  m.ClearMessage();
  const int flag = CVodeReInit(m.mem, t, m.work);
  if (flag != CV_SUCCESS) m.Fail("CVodeReInit", flag, std::numeric_limits<double>::quiet_NaN());
  m.t = t;
  m.steps_since_init = 0;
  m.called_since_init = false;
  m.current_t_stop = std::numeric_limits<double>::quiet_NaN();
  m.steps_towards_stop = 0;
  m.pending_exception = nullptr;
  m.non_finite_seen = false;
  ++m.restarts;
}

double CvodeIntegrator::Step(double t_stop) {
  Impl& m = *impl_;
  m.RequireInitialized("Step");
  if (!(t_stop >= m.t)) {
    std::ostringstream message;
    message.precision(17);
    message << IntegratorKindName(m.kind) << ": Step: t_stop = " << t_stop
            << " is before the current time t = " << m.t;
    throw std::invalid_argument(message.str());
  }
  if (t_stop == m.t) return m.t;
  if (t_stop != m.current_t_stop) {
    m.current_t_stop = t_stop;
    m.steps_towards_stop = 0;
  }
  if (!m.called_since_init) {
    // CVODE refuses a first step to a stop time within round-off of t0 (CV_TOO_CLOSE). The state
    // cannot change measurably over such a gap: move the clock only.
    const double round_off =
        4.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(m.t), std::abs(t_stop));
    if (t_stop - m.t <= round_off) {
      m.t = t_stop;
      return m.t;
    }
  }
  if (m.steps_towards_stop >= m.settings.max_steps) {
    std::ostringstream message;
    message.precision(17);
    message << IntegratorKindName(m.kind) << ": max_steps = " << m.settings.max_steps
            << " steps taken at t = " << m.t << " without reaching t_stop = " << t_stop;
    throw IntegratorError(message.str());
  }

  m.ClearMessage();
  m.non_finite_seen = false;
  int flag = CVodeSetStopTime(m.mem, t_stop);
  if (flag != CV_SUCCESS) m.Fail("CVodeSetStopTime", flag, t_stop);
  sunrealtype t_reached = m.t;
  flag = CVode(m.mem, t_stop, m.work, &t_reached, CV_ONE_STEP);
  m.called_since_init = true;
  if (m.pending_exception) {
    std::exception_ptr exception = m.pending_exception;
    m.pending_exception = nullptr;
    std::rethrow_exception(exception);
  }
  if (flag < 0) m.Fail("CVode", flag, t_stop);
  if (!(t_reached > m.t) && flag != CV_TSTOP_RETURN) {
    std::ostringstream message;
    message.precision(17);
    message << IntegratorKindName(m.kind) << ": no progress at t = " << m.t
            << " (step size below the resolution of t)";
    if (m.non_finite_seen) {
      message << "; the right-hand side returned NaN or Inf at t = " << m.non_finite_t;
    }
    throw IntegratorError(message.str());
  }

  ++m.steps_since_init;
  ++m.steps_towards_stop;
  const double* y = N_VGetArrayPointer(m.work);
  std::copy(y, y + m.n, m.x.begin());
  if (flag == CV_TSTOP_RETURN || t_reached >= t_stop) {
    m.t = t_stop;
    m.steps_towards_stop = 0;
  } else {
    m.t = t_reached;
  }
  return m.t;
}

double CvodeIntegrator::time() const { return impl_->t; }

const double* CvodeIntegrator::state() const { return impl_->x.data(); }

void CvodeIntegrator::InterpolateState(double t, double* x) const {
  Impl& m = *impl_;
  m.RequireInitialized("InterpolateState");
  if (t == m.t || (m.steps_since_init == 0 &&
                   std::abs(t - m.t) <= 4.0 * std::numeric_limits<double>::epsilon() *
                                            std::max(std::abs(t), std::abs(m.t)))) {
    std::copy(m.x.begin(), m.x.end(), x);
    return;
  }
  std::ostringstream message;
  message.precision(17);
  if (m.steps_since_init == 0) {
    message << IntegratorKindName(m.kind) << ": InterpolateState: t = " << t
            << " but no step since (re)initialisation at t = " << m.t;
    throw std::out_of_range(message.str());
  }
  N_VSetArrayPointer(x, m.interp);
  m.ClearMessage();
  const int flag = CVodeGetDky(m.mem, t, 0, m.interp);
  N_VSetArrayPointer(nullptr, m.interp);
  if (flag == CV_SUCCESS) return;
  sunrealtype t_current = m.t;
  sunrealtype h_last = 0.0;
  CVodeGetCurrentTime(m.mem, &t_current);
  CVodeGetLastStep(m.mem, &h_last);
  message << IntegratorKindName(m.kind) << ": InterpolateState: t = " << t
          << " is outside the last step [" << t_current - h_last << ", " << m.t << "]";
  throw std::out_of_range(message.str());
}

const IntegratorStats& CvodeIntegrator::stats() const {
  Impl& m = *impl_;
  if (!m.initialized()) return m.stats;
  const IntegratorStats current = m.CountersSinceInit();
  m.stats.steps = m.before_reinit.steps + current.steps;
  m.stats.rhs_evaluations =
      m.before_reinit.rhs_evaluations + current.rhs_evaluations + m.jacobian_rhs_evaluations;
  m.stats.error_test_failures = m.before_reinit.error_test_failures + current.error_test_failures;
  m.stats.jacobian_evaluations =
      m.before_reinit.jacobian_evaluations + current.jacobian_evaluations;
  m.stats.restarts = m.restarts;
  return m.stats;
}

}  // namespace forcesync::systems
