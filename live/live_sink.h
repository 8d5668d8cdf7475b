#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "live/foxglove_server.h"
#include "live/live_channel.h"

namespace forcesync::systems {
class Logger;
}

namespace forcesync::live {

/// What any loop that ticks (a systems::Simulator, the real-time runner, an emulator) hands the
/// live server: the rows of its trajectory grouped into channels, free-form channels (monitors'
/// V(t) and bound, a supervisor's state, faults), and the run's progress. It adds the channels to
/// the server before the run and publishes from the run's thread during it, lock-free and
/// allocation-free (FoxgloveServer::Publish).
///
/// Rows: SetColumns() names the columns of a row (column 0 is the time "t"; a Logger's
/// column_names()), AddRowChannel() makes a channel of some of them ("/trajectory/force" →
/// {"f", "f_filtered"}), PublishRow() publishes one row on every row channel and moves the run's
/// time (the server's time messages). AttachTo(logger) does all of it for a systems::Logger
/// (through Logger::SetRowHook), so every row the simulator logs is published as it is logged.
///
/// Progress: with SetFinalTime(t_final) every row also publishes, at most every
/// progress_period of run time, "/run/progress" {t_final, fraction}.
///
/// Throttling: a channel made with min_period > 0 [s of run time] publishes at most once per
/// min_period (for monitors that run after every integrator step).
///
/// Threads: make the channels (AddRowChannel, AddChannel, SetFinalTime) before the run; during it
/// only the run's thread calls PublishRow and Publish.
class LiveSink {
 public:
  /// `server` must outlive the sink (it need not be started yet).
  explicit LiveSink(FoxgloveServer* server);

  /// The column names of a row, column 0 "t" (std::invalid_argument otherwise). Once, before
  /// AddRowChannel.
  void SetColumns(std::vector<std::string> columns);
  /// A channel of the named columns (at most LiveMessage::kMaxNumbers), published by PublishRow.
  /// `units`: one per column, or empty. Refuses unknown columns, naming the known ones.
  int AddRowChannel(std::string topic, const std::vector<std::string>& columns,
                    const std::vector<std::string>& units = {}, double min_period = 0.0);
  /// Channels of every column, `per_channel` columns each, named "<prefix>/<first column>…":
  /// the whole trajectory when the caller does not group it. Returns their ids.
  std::vector<int> AddAllColumns(const std::string& prefix, int per_channel = 16);
  /// Publishes `row` (one value per column, row[0] = t) on every row channel. Run's thread.
  void PublishRow(std::span<const double> row);
  /// SetColumns(logger->column_names()) and a row hook that publishes every recorded row; the
  /// logger must outlive its runs with the hook (or be given another hook).
  void AttachTo(systems::Logger* logger);

  /// A free-form channel (fields in the order Publish takes them).
  int AddChannel(std::string topic, std::string schema_name, std::vector<LiveField> fields,
                 double min_period = 0.0);
  /// Publishes on a free-form or row channel at run time t [s]. Run's thread; false if dropped
  /// (queue full) or throttled.
  bool Publish(int channel, double t, std::span<const double> numbers,
               std::span<const std::string_view> texts = {});

  /// Publishes the run's progress with every row from now on: t_final > 0 [s].
  void SetFinalTime(double t_final, double progress_period = 0.05);

  FoxgloveServer& server() { return *server_; }

 private:
  struct RowChannel {
    int id;
    std::vector<int> columns;
  };
  struct Throttle {
    double min_period = 0.0;
    double last = -1e300;
  };
  bool Due(int channel, double t);

  FoxgloveServer* server_;
  std::vector<std::string> columns_;
  std::vector<RowChannel> row_channels_;
  std::vector<Throttle> throttles_;  ///< by channel id
  int progress_channel_ = -1;
  double t_final_ = 0.0;
  double progress_period_ = 0.05;
  double last_progress_ = -1e300;
};

}  // namespace forcesync::live
