#include "live/live_sink.h"

#include <cmath>
#include <stdexcept>

#include "live/live_message.h"
#include "systems/simulation/logger.h"

namespace forcesync::live {

LiveSink::LiveSink(FoxgloveServer* server) : server_(server) {
  if (server_ == nullptr) throw std::invalid_argument("LiveSink: null server");
}

void LiveSink::SetColumns(std::vector<std::string> columns) {
  if (columns.empty() || columns[0] != "t")
    throw std::invalid_argument("LiveSink::SetColumns: column 0 must be the time \"t\"");
  if (!row_channels_.empty())
    throw std::invalid_argument(
        "LiveSink::SetColumns: row channels exist already; set the "
        "columns once, before AddRowChannel");
  columns_ = std::move(columns);
}

bool LiveSink::Due(int channel, double t) {
  if (channel < 0 || channel >= static_cast<int>(throttles_.size())) return true;
  Throttle& th = throttles_[channel];
  if (th.min_period > 0.0 && t - th.last < th.min_period) return false;
  th.last = t;
  return true;
}

int LiveSink::AddRowChannel(std::string topic, const std::vector<std::string>& columns,
                            const std::vector<std::string>& units, double min_period) {
  if (columns_.empty())
    throw std::invalid_argument("LiveSink::AddRowChannel('" + topic +
                                "'): no columns; call SetColumns or AttachTo first");
  if (!units.empty() && units.size() != columns.size())
    throw std::invalid_argument("LiveSink::AddRowChannel('" + topic +
                                "'): " + std::to_string(units.size()) + " units for " +
                                std::to_string(columns.size()) + " columns (give one per column)");
  RowChannel rc;
  std::vector<LiveField> fields;
  for (size_t k = 0; k < columns.size(); ++k) {
    int found = -1;
    for (size_t c = 1; c < columns_.size(); ++c)
      if (columns_[c] == columns[k]) found = static_cast<int>(c);
    if (found < 0) {
      std::string known;
      for (size_t c = 1; c < columns_.size(); ++c) known += (c > 1 ? ", " : "") + columns_[c];
      throw std::invalid_argument("LiveSink::AddRowChannel('" + topic + "'): no column '" +
                                  columns[k] + "'; the columns are: " + known);
    }
    rc.columns.push_back(found);
    fields.push_back({columns[k], LiveField::Kind::kNumber, units.empty() ? "" : units[k]});
  }
  rc.id =
      AddChannel(std::move(topic), "forcesync.TrajectoryColumns", std::move(fields), min_period);
  row_channels_.push_back(std::move(rc));
  return row_channels_.back().id;
}

std::vector<int> LiveSink::AddAllColumns(const std::string& prefix, int per_channel) {
  if (per_channel < 1 || per_channel > LiveMessage::kMaxNumbers)
    throw std::invalid_argument("LiveSink::AddAllColumns: per_channel " +
                                std::to_string(per_channel) + " is out of range; allowed [1, " +
                                std::to_string(LiveMessage::kMaxNumbers) + "]");
  std::vector<int> ids;
  for (size_t c = 1; c < columns_.size(); c += static_cast<size_t>(per_channel)) {
    std::vector<std::string> group;
    for (size_t k = c; k < columns_.size() && k < c + static_cast<size_t>(per_channel); ++k)
      group.push_back(columns_[k]);
    ids.push_back(AddRowChannel(prefix + "/" + group.front(), group));
  }
  return ids;
}

void LiveSink::PublishRow(std::span<const double> row) {
  if (row.empty()) return;
  const double t = row[0];
  double values[LiveMessage::kMaxNumbers];
  for (const RowChannel& rc : row_channels_) {
    if (!Due(rc.id, t)) continue;
    size_t n = 0;
    for (int c : rc.columns) values[n++] = static_cast<size_t>(c) < row.size() ? row[c] : NAN;
    server_->Publish(rc.id, t, std::span<const double>(values, n));
  }
  server_->PublishTime(t);
  if (progress_channel_ >= 0 && t - last_progress_ >= progress_period_) {
    last_progress_ = t;
    const double p[2] = {t_final_, std::min(1.0, std::max(0.0, t / t_final_))};
    server_->Publish(progress_channel_, t, p);
  }
}

void LiveSink::AttachTo(systems::Logger* logger) {
  SetColumns(logger->column_names());
  logger->SetRowHook([this](std::span<const double> row) { PublishRow(row); });
}

int LiveSink::AddChannel(std::string topic, std::string schema_name, std::vector<LiveField> fields,
                         double min_period) {
  if (!(min_period >= 0.0) || !std::isfinite(min_period))
    throw std::invalid_argument("LiveSink::AddChannel('" + topic + "'): min_period " +
                                std::to_string(min_period) + " s; it must be finite and ≥ 0");
  const int id =
      server_->AddChannel(LiveChannel(std::move(topic), std::move(schema_name), std::move(fields)));
  if (static_cast<int>(throttles_.size()) <= id) throttles_.resize(static_cast<size_t>(id) + 1);
  throttles_[id].min_period = min_period;
  return id;
}

bool LiveSink::Publish(int channel, double t, std::span<const double> numbers,
                       std::span<const std::string_view> texts) {
  if (!Due(channel, t)) return false;
  return server_->Publish(channel, t, numbers, texts);
}

void LiveSink::SetFinalTime(double t_final, double progress_period) {
  if (!(t_final > 0.0) || !std::isfinite(t_final))
    throw std::invalid_argument("LiveSink::SetFinalTime: t_final " + std::to_string(t_final) +
                                " s; it must be finite and > 0");
  if (!(progress_period > 0.0))
    throw std::invalid_argument("LiveSink::SetFinalTime: progress period must be > 0 s");
  t_final_ = t_final;
  progress_period_ = progress_period;
  if (progress_channel_ < 0)
    progress_channel_ = AddChannel(
        "/run/progress", "forcesync.RunProgress",
        {{"t_final", LiveField::Kind::kNumber, "s"}, {"fraction", LiveField::Kind::kNumber, "1"}});
}

}  // namespace forcesync::live
