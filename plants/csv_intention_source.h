#pragma once

#include <string>
#include <vector>

#include "systems/framework/leaf_system.h"

namespace forcesync::plants {

/// A recorded motion intention read from a CSV file, linearly interpolated in time:
///
///     x_h(t) = x_0 for t ≤ t_0,  x_{n−1} for t ≥ t_{n−1},
///              x_i + (t − t_i)/(t_{i+1} − t_i) (x_{i+1} − x_i) for t_i ≤ t < t_{i+1}.
///
///   ┌────────────────────┐
///   │ CsvIntentionSource │──▶ x_h        double [m]
///   └────────────────────┘
/// No inputs (Feedthrough::None()), no state; evaluation is a binary search (no allocation).
///
/// File format: a header line `t,x_h` (spaces around the names and a trailing '\r' allowed), then
/// one row `t,x_h` per line, t [s] and x_h [m] finite numbers, t strictly increasing, at least one
/// row; empty lines are skipped. Everything is read in the constructor, which throws
/// systems::ParameterError naming the block, the file and (for content errors) the 1-based line:
/// missing/unreadable file, bad header, a row that is not two numbers, non-finite values,
/// non-increasing t, no rows.
class CsvIntentionSource final : public systems::LeafSystem {
 public:
  CsvIntentionSource(std::string name, const std::string& path);

  const systems::OutputPort<double>& get_output() const { return y_; }
  const std::vector<double>& times() const { return t_; }
  const std::vector<double>& values() const { return x_; }
  /// x_h(t) as defined above.
  double ValueAt(double t) const;

 private:
  std::vector<double> t_, x_;
  systems::OutputPort<double> y_;
};

}  // namespace forcesync::plants
