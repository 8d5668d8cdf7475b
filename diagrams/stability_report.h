#pragma once

#include <limits>
#include <string>
#include <vector>

namespace forcesync::diagrams {

/// What the Lyapunov monitors (StabilityMonitors) found along one run: every statement of
/// docs/equations.md §5 that applies to the run's law, under both readings of the proof
/// (docs/stability_analysis.md, "Lyapunov monitors"). Units SI; V in the units of θ̃²/γ.
struct StabilityReport {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  /// One decrease inequality checked on every controller tick interval [t_k, t_{k+1}]:
  ///   plain (28)/(36)/(40):  V(t_{k+1}) − V(t_k) ≤ −c ∫ f² dt + tol,
  ///   Lemma 2's form:        V(t_{k+1}) − V(t_k) ≤ ∫ (−c f² + e f) dt + tol,  e = x − x_d,
  /// and in integrated form from the first checked tick.
  struct Inequality {
    std::string name;       ///< "Theorem 1 (28), corrected reading, Lemma 2 form"
    std::string equation;   ///< "(28)", "(36)", "(40)"
    std::string reading;    ///< "paper" | "corrected" (the true k-parameters' signs)
    std::string form;       ///< "plain" | "lemma2"
    std::string statement;  ///< the inequality in words
    double c = kNaN;        ///< the dissipation coefficient (1/k_h; 1/k_h + λ/2 for (36))
    double start_time = 0;  ///< intervals checked from here on [s]
    double v_initial = kNaN, v_final = kNaN;
    long intervals = 0, violations = 0;
    double worst_margin = kNaN;
    double worst_t_begin = kNaN, worst_t_end = kNaN;  ///< the worst interval [s]
    double worst_v_begin = kNaN, worst_v_end = kNaN, worst_supply = kNaN;
    double first_violation_time = kNaN;  ///< start of the first broken interval [s]
    /// Σ max(0, ΔV − S) over the intervals, and Σ |S| (what the inequality asks V to fall by).
    double summed_excess = kNaN, required_decrease = kNaN;
    /// The integrated form V(t) − V(t_0) ≤ ∫ w + tol: its margin at the end and its worst.
    double cumulative_margin = kNaN, worst_cumulative_margin = kNaN;
    double worst_cumulative_time = kNaN;
    bool holds() const { return intervals > 0 && violations == 0; }
    bool cumulative_holds() const { return intervals > 0 && worst_cumulative_margin >= 0; }
    /// (t, V(t), V(t_0) + ∫ w) for the plot, decimated.
    std::vector<double> t, v, bound;
  };

  /// ∫₀ᵗ f² dt ≤ V(0)/c (f ∈ L2), per reading.
  struct L2Budget {
    std::string reading;
    double integral = kNaN;  ///< ∫ f² dt over the checked part of the run [N² s]
    double bound = kNaN;     ///< V(t_0)/c
    bool holds() const { return integral <= bound; }
  };

  /// Theorem 3's ideal weights: the least-squares fit of x_h over the run's basis values (a first
  /// pass of the same run), and its residual, the approximation error the robust term ε of (21)
  /// must dominate.
  struct NetworkFit {
    bool fitted = false;
    int weights = 0;
    long samples = 0;
    double residual_rms = kNaN;  ///< [m]
    double residual_max = kNaN;  ///< max |x_h − w*ᵀ s| over the ticks [m]
    double target_rms = kNaN;    ///< RMS of x_h [m], for scale
    double epsilon = kNaN;       ///< ε of (21) [m]
    bool epsilon_dominates() const { return fitted && epsilon >= residual_max; }
    std::vector<double> ideal_weights;  ///< w* (constant basis first, if any)
  };

  bool checked = false;           ///< the monitors ran (monitor.lyapunov)
  std::string theorem;            ///< "Theorem 1" | "Theorem 2" | "Theorem 3" | "" (no estimator)
  std::string lyapunov_function;  ///< its definition in words
  std::string c_h_law;            ///< the ĉ_h law that ran: "paper" | "corrected"
  std::string gamma_reading;      ///< how γ was read: "continuous" | "per-tick"
  bool robust_variants = false;   ///< a robust variant was on (the plain proofs do not apply)
  /// "continuous" (true f, tip x) | "sampled" (the idealised loop) | "ticks" (the robot: the
  /// measurements at each control tick, the integrals by the trapezoid rule between them)
  std::string signals;
  /// Where the statements' quantities come from (docs/stability_analysis.md, "On the robot: what
  /// V can be evaluated from"). In a simulation both are "simulation" (the simulated world's true
  /// f, x_h and human parameters). On the robot (a world without an intention port) `measured` is
  /// "measured": f is the sensor's torque, x, x_d and θ̂ as the loop had them (∫f², ∫e f, ∫e²,
  /// e → 0, f → 0, every state bounded, θ̂'s evolution), and `model` is "model": V, its
  /// inequalities and the L2 budget need x_h and θ = (c_h, k1, k2, k_h), which are taken from the
  /// config's human model (human.*, the scenario's intention: what `simulate` would use).
  std::string measured_basis = "simulation";
  std::string model_basis = "simulation";
  std::string basis_note;   ///< one sentence saying so on the robot ("" in a simulation)
  std::string not_checked;  ///< why no Lyapunov function was watched (e.g. impedance), or ""
  double tick = kNaN;       ///< controller period [s]
  long ticks = 0;           ///< ticks seen
  std::vector<Inequality> inequalities;  ///< paper plain, paper Lemma 2, corrected plain, Lemma 2
  std::vector<L2Budget> l2_budgets;      ///< paper, corrected

  /// Lemma 2's tracking error e = x − x_d (the tip along the human's axis minus the command).
  double e_l2_squared = kNaN;  ///< ∫ e² dt [m² s]
  double e_rms = kNaN;         ///< over the run [m]
  double e_tail_rms = kNaN;    ///< over the last quarter [m]
  double e_max = kNaN;         ///< max |e| at the ticks [m]
  /// e → 0: the tail RMS is below a tenth of the run's RMS (or below 1e-6 m).
  bool e_decays = false;

  /// Every state bounded: max |x| over the dynamic state (checked every 10 ticks).
  double max_abs_state = kNaN;
  std::string max_state_name;
  double state_bound = kNaN;
  bool states_bounded = false;

  /// f → 0: RMS of the true f over the last quarter of the run below `converged_rms`.
  double f_tail_rms = kNaN;
  double f_tail_start = kNaN;  ///< [s]
  double converged_rms = kNaN;
  bool f_converges = false;

  NetworkFit fit;

  /// θ̂ = [x̂_h, ĉ_h, k̂1, k̂2] at the first and at the last tick seen (empty without an estimator).
  std::vector<double> estimate_initial, estimate_final;

  bool stopped = false;     ///< monitor.stop stopped the run
  std::string stop_reason;  ///< the broken interval, its time and values

  /// The inequality of `reading` ("paper" | "corrected") and `form` ("plain" | "lemma2"), or null.
  const Inequality* Find(const std::string& reading, const std::string& form) const {
    for (const Inequality& i : inequalities)
      if (i.reading == reading && i.form == form) return &i;
    return nullptr;
  }
};

}  // namespace forcesync::diagrams
