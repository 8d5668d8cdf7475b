#pragma once

#include <functional>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "systems/framework/output_port.h"

namespace forcesync::systems {

class Context;

/// Records chosen output ports at a fixed period (t = k·period) into memory and writes them as CSV
/// with a header row of named columns ("t,arm.tip_position[0],…"). Add it to a Simulator before
/// the run; rows are recorded after the discrete events of their instant. Memory is reserved when
/// a run starts, so recording allocates nothing while stepping.
class Logger {
 public:
  /// period > 0 [s].
  explicit Logger(double period);

  /// Logs every component of `port`. The column names are `name` (default: the port's full name),
  /// with "[i]" or ".component" appended for multi-component values, or exactly `columns` if given
  /// (one per component).
  template <typename T>
  void AddPort(const OutputPort<T>& port, std::string name = "",
               std::vector<std::string> columns = {}) {
    AddPortBase(port.base(), std::move(name), std::move(columns));
  }
  void AddPortBase(const OutputPortBase& port, std::string name = "",
                   std::vector<std::string> columns = {});

  /// Called with every row as it is recorded (row[0] is t, then one value per column), after the
  /// row is checked finite (a row the Simulator drops for a NaN/Inf is not passed on): a live view
  /// of the run (live::LiveSink). Called on the simulating thread while stepping, so it must not
  /// block or allocate; set it before the run. An empty hook (the default) costs one test per row.
  using RowHook = std::function<void(std::span<const double> row)>;
  void SetRowHook(RowHook hook) { row_hook_ = std::move(hook); }

  double period() const { return period_; }
  /// "t" then one name per logged double.
  const std::vector<std::string>& column_names() const { return names_; }
  int num_columns() const { return static_cast<int>(names_.size()); }
  int num_rows() const {
    return num_columns() == 0 ? 0 : static_cast<int>(data_.size()) / num_columns();
  }
  /// Value at row r, column c (column 0 is time).
  double at(int r, int c) const { return data_[static_cast<size_t>(r) * num_columns() + c]; }
  /// The whole column of that name; throws std::invalid_argument naming the known columns.
  std::vector<double> Column(const std::string& name) const;
  int ColumnIndex(const std::string& name) const;

  /// Writes CSV: the header row, then one row per record, every value in the shortest form that
  /// reads back to the same double ("nan"/"inf" for non-finite values). The path form writes to
  /// a temporary of its own beside the file ("<path>.tmp.<pid>.<n>", created exclusively) and
  /// renames it over the file, so a failed write leaves no half file and no temporary; it throws
  /// std::runtime_error naming the path.
  void WriteCsv(std::ostream& out) const;
  void WriteCsv(const std::string& path) const;

  // Used by the Simulator.
  void Bind(const Context& context);
  void Reserve(int more_rows);
  /// Appends the row for time t; returns the index of the first non-finite column or −1.
  int Record(const Context& context, double t);
  /// Removes the last row (the Simulator drops a row that holds a NaN/Inf before it stops the run,
  /// so that everything logged is finite).
  void DropLastRow();
  /// The port behind column c (c ≥ 1).
  const OutputPortBase& PortOfColumn(int c) const;

 private:
  struct Entry {
    const OutputPortBase* port;
    int flat_index;
    int first_column;
  };
  double period_;
  bool bound_ = false;
  std::vector<Entry> entries_;
  std::vector<std::string> names_{"t"};
  std::vector<double> data_;
  RowHook row_hook_;
};

}  // namespace forcesync::systems
