#include "study/sweep_directory.h"

#include <fstream>
#include <sstream>

#include "analysis/atomic_file.h"
#include "analysis/json_summary.h"
#include "study/run_output.h"
#include "study/stability_map.h"
#include "study/sweep_row.h"
#include "study/usage_error.h"

namespace forcesync::study {
namespace {

nlohmann::json PlanJson(const SweepPlan& plan) {
  return {{"format", "forcesync sweep plan v1"},
          {"plan", plan.fingerprint()},
          {"file", plan.spec().file},
          {"runs", plan.size()},
          {"varied_keys", plan.varied_keys()},
          {"columns", SweepColumns(plan)}};
}

}  // namespace

std::filesystem::path SweepDirectory::JournalPath(const SweepShard& shard) const {
  return journal_dir() /
         ("shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".csv");
}

SweepDirectory SweepDirectory::Open(const std::filesystem::path& dir, const SweepPlan& plan,
                                    const SweepShard& shard, bool resume, bool merge_only) {
  SweepDirectory out(dir, plan);
  const std::filesystem::path plan_file = dir / "plan.json";
  std::error_code ec;
  const bool has_plan = std::filesystem::exists(plan_file, ec);
  if (has_plan) {
    nlohmann::json existing;
    try {
      std::ifstream in(plan_file);
      existing = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
      throw UsageError("'" + plan_file.string() + "' is not a sweep plan (" + e.what() +
                       "); choose another --out");
    }
    const std::string fingerprint = existing.value("plan", std::string());
    if (fingerprint != plan.fingerprint())
      throw UsageError("'" + dir.string() + "' holds another sweep (plan " + fingerprint +
                       ", this one is " + plan.fingerprint() +
                       "); choose another --out, or remove the directory");
    if (!merge_only && !resume && std::filesystem::exists(out.JournalPath(shard), ec))
      throw UsageError("'" + dir.string() + "' already holds results of this sweep" +
                       (shard.count > 1 ? " (shard " + shard.Text() + ")" : std::string()) +
                       "; pass --resume to continue it, or choose another --out");
  } else if (merge_only) {
    throw UsageError("--merge: '" + dir.string() + "' holds no sweep (no plan.json)");
  }
  if (merge_only) return out;
  PrepareOutputDirectory(dir);
  if (!has_plan) analysis::JsonSummary::WriteTo(PlanJson(plan), plan_file);
  return out;
}

std::vector<SweepRow> SweepDirectory::ReadRows(JournalReadReport* report) const {
  return SweepJournal::ReadAll(journal_dir(), plan_->fingerprint(), SweepColumns(*plan_).size(),
                               plan_->size(), report, VerdictColumn(*plan_));
}

std::vector<std::string> SweepDirectory::WriteOutputs(const SweepTable& table, bool plots,
                                                      const nlohmann::json& run_info) const {
  std::vector<std::string> files;
  if (plots && table.plan().spec().map) {
    WriteStabilityMap(table, dir_ / "stability_map.png");
    files.push_back("stability_map.png");
  }
  analysis::AtomicFile::Write(dir_ / "results.json", table.Json().dump(1) + "\n", "sweep");
  files.push_back("results.json");
  analysis::JsonSummary::WriteTo(run_info, dir_ / "run_info.json");
  files.push_back("run_info.json");
  // Last: results.csv is the mark of a complete sweep.
  analysis::AtomicFile::Write(dir_ / "results.csv", table.CsvText(), "sweep");
  files.push_back("results.csv");
  return files;
}

}  // namespace forcesync::study
