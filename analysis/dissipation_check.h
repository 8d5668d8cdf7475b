#pragma once

#include <limits>
#include <string>
#include <vector>

namespace forcesync::analysis {

/// Checks a dissipation inequality of a storage (Lyapunov) function V on every interval between
/// consecutive sample instants t_k — for a sampled controller, its ticks — and in integrated form:
///
///     interval k:   V(t_{k+1}) − V(t_k) ≤ S_k + tol_k,    S_k = ∫_{t_k}^{t_{k+1}} w dt,
///                   tol_k = atol + rtol (|V(t_{k+1}) − V(t_k)| + ∫ |w| dt);
///     integrated:   V(t_k) − V(t_0) ≤ Σ_{j<k} S_j + atol + rtol (|V(t_0)| + Σ ∫ |w| dt).
///
/// The caller integrates the supply rate w over each interval (in whatever way suits its signals:
/// trapezoid over integrator steps, or a held value times the interval) and hands the sample
/// (t_{k+1}, V(t_{k+1}), S_k, ∫|w|) to Add(). Only intervals that begin at or after
/// Options::start_time are checked (Theorem 2's inequality holds from t ≥ T); the integrated form
/// starts at the first checked sample.
///
/// Margin of an interval: S_k + tol_k − (V(t_{k+1}) − V(t_k)); a negative margin is a violation.
/// Results: the number of intervals checked and broken, the worst margin with its interval and
/// values, the first violation, the summed excess Σ max(0, ΔV − S) (the total by which V fell
/// less than the inequality asks — the figure that shows whether a reading is "nearly right" or
/// wrong), the required decrease Σ |S| it compares to, and the integrated form's worst and final
/// margins. A record of (t, V, V(t_0) + Σ S) every `decimation`-th sample for plots, in memory
/// reserved up front: when full, every second sample is dropped and the decimation doubled.
/// Add() allocates nothing. Units: those of V (and of S, which must match).
class DissipationCheck {
 public:
  /// Every interval also allows this many ulps of |V(t_k)| + |V(t_k+1)|: V's round-off. V is
  /// recomputed each sample from differences (θ̂ − θ) and sums of squares, so a V that does not
  /// move changes by tens of ulps (the wrist's V1 at rest: 0.021875 by −4.9e-16, 50 ulps of
  /// |V(t_k)| + |V(t_k+1)|); 256 is 5× that and still 6e-14 relative, far below any change the
  /// monitors judge.
  static constexpr double kRoundoffUlps = 256.0;

  struct Options {
    std::string name = "dissipation";                              ///< used in messages
    double absolute_tolerance = 1e-15;                             ///< atol ≥ 0 [units of V]
    double relative_tolerance = 1e-6;                              ///< rtol ≥ 0
    double start_time = -std::numeric_limits<double>::infinity();  ///< first interval's start
    int decimation = 1;      ///< record every N-th sample, ≥ 1
    int max_samples = 4096;  ///< reserved record length, ≥ 2
  };
  /// One interval's figures.
  struct Interval {
    double t_begin = std::numeric_limits<double>::quiet_NaN();
    double t_end = std::numeric_limits<double>::quiet_NaN();
    double v_begin = std::numeric_limits<double>::quiet_NaN();
    double v_end = std::numeric_limits<double>::quiet_NaN();
    double supply = std::numeric_limits<double>::quiet_NaN();  ///< S_k
    double margin = std::numeric_limits<double>::infinity();
  };

  /// Options are checked (std::invalid_argument naming the option).
  explicit DissipationCheck(Options options);
  DissipationCheck() : DissipationCheck(Options{}) {}

  /// Forgets all samples (keeps the reserved memory).
  void Reset();
  /// The first sample (t_0, V(t_0)): before any Add(), or Add() takes its first call as t_0.
  void Start(double t, double v);
  /// The sample at the end of an interval: t, V(t), S = ∫ w dt and ∫ |w| dt over the interval
  /// since the previous sample. Returns false if this interval breaks the inequality. An interval
  /// that begins before start_time only moves the start (it is neither checked nor integrated).
  /// A non-finite V or S counts as a violation with margin −inf.
  bool Add(double t, double v, double supply, double abs_supply);

  const Options& options() const { return options_; }
  bool started() const { return started_; }
  /// No interval broken (true before any).
  bool ok() const { return violations_ == 0; }
  long intervals() const { return intervals_; }
  long violations() const { return violations_; }
  const Interval& worst() const { return worst_; }
  const Interval& first_violation() const { return first_; }
  double summed_excess() const { return summed_excess_; }
  /// Σ |S_k| over the checked intervals: the scale of summed_excess.
  double required_decrease() const { return required_; }
  double initial_time() const { return t0_; }
  double initial_value() const { return v0_; }
  double last_time() const { return t_last_; }
  double last_value() const { return v_last_; }
  /// Σ S_k since t_0.
  double supply_integral() const { return supply_sum_; }
  /// The integrated form's margin at the last sample and its worst over the samples (+inf before).
  double cumulative_margin() const { return cumulative_margin_; }
  double worst_cumulative_margin() const { return worst_cumulative_margin_; }
  double worst_cumulative_time() const { return worst_cumulative_time_; }
  /// The record for plots: t, V(t), V(t_0) + Σ S (the bound V must stay under).
  const std::vector<double>& recorded_times() const { return times_; }
  const std::vector<double>& recorded_values() const { return values_; }
  const std::vector<double>& recorded_bounds() const { return bounds_; }
  /// One line: name, verdict, intervals, violations, worst margin and its interval, excess.
  std::string Summary() const;

 private:
  void Record(double t, double v, double bound);

  Options options_;
  bool started_ = false;
  long samples_ = 0;
  long decimation_ = 1;
  double t0_ = 0.0, v0_ = 0.0, t_last_ = 0.0, v_last_ = 0.0;
  double supply_sum_ = 0.0, abs_supply_sum_ = 0.0;
  long intervals_ = 0, violations_ = 0;
  double summed_excess_ = 0.0, required_ = 0.0;
  Interval worst_, first_;
  double cumulative_margin_ = std::numeric_limits<double>::infinity();
  double worst_cumulative_margin_ = std::numeric_limits<double>::infinity();
  double worst_cumulative_time_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> times_, values_, bounds_;
};

}  // namespace forcesync::analysis
