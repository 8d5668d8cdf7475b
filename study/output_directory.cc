#include "study/output_directory.h"

#include <signal.h>
#include <sys/types.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "analysis/atomic_file.h"
#include "study/usage_error.h"

namespace forcesync::study {
namespace {

namespace fs = std::filesystem;

/// The most a summary.json we read back may have (ours are a few hundred kB at most).
constexpr std::uintmax_t kMaxManifestBytes = 16u << 20;

/// A relative path that stays inside the directory: no root, no "..", no ".", no empty part, no
/// control character.
bool InsideRelative(const std::string& p) {
  if (p.empty() || p.size() > 4096) return false;
  for (unsigned char c : p)
    if (c < 0x20 || c == 0x7f) return false;
  const fs::path path(p);
  if (path.is_absolute() || path.has_root_name() || path.has_root_directory()) return false;
  for (const fs::path& part : path)
    if (part.empty() || part == ".." || part == ".") return false;
  return true;
}

/// The files whose `files` list what a run wrote: a run's summary.json, a hardware dry run's
/// preflight.json.
constexpr const char* kManifests[] = {"summary.json", "preflight.json"};

/// The `files` of DIR/`name` if it is forcesync's, else nothing.
std::vector<std::string> ReadManifest(const fs::path& dir, const char* name) {
  std::vector<std::string> files;
  const fs::path summary = dir / name;
  std::error_code ec;
  if (!fs::is_regular_file(summary, ec) || fs::file_size(summary, ec) > kMaxManifestBytes)
    return files;
  std::ifstream in(summary, std::ios::binary);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || j.value("tool", std::string()) != "forcesync") return files;
  const auto it = j.find("files");
  if (it == j.end() || !it->is_array()) return files;
  for (const nlohmann::json& f : *it)
    if (f.is_string() && InsideRelative(f.get<std::string>()))
      files.push_back(f.get<std::string>());
  return files;
}

/// "<name>.tmp.<pid>.<n>" → pid, or -1.
long TemporaryPid(const std::string& file, const std::string& name) {
  const std::string prefix = name + ".tmp.";
  if (file.rfind(prefix, 0) != 0) return -1;
  const std::string rest = file.substr(prefix.size());
  const size_t dot = rest.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == rest.size()) return -1;
  for (size_t i = 0; i < rest.size(); ++i)
    if (i != dot && !std::isdigit(static_cast<unsigned char>(rest[i]))) return -1;
  return std::stol(rest.substr(0, dot));
}

bool ProcessGone(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

}  // namespace

OutputDirectory OutputDirectory::Prepare(const fs::path& dir) {
  const std::string text = dir.string();
  if (text.empty()) throw UsageError("--out: the output directory must not be empty");
  for (unsigned char c : text)
    if (c < 0x20 || c == 0x7f)
      throw UsageError(
          "--out: the path contains a control character (e.g. a newline or a tab); "
          "not allowed in an output directory");
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status))
      throw UsageError("--out '" + text + "': exists and is not a directory");
  } else {
    fs::create_directories(dir, ec);
    if (ec) throw UsageError("--out '" + text + "': cannot create the directory: " + ec.message());
  }
  fs::path probe;
  try {
    probe = analysis::AtomicFile::CreateTemporaryBeside(dir / ".forcesync-probe", "--out");
  } catch (const std::exception& e) {
    throw UsageError("--out '" + text + "': the directory is not writable (" + e.what() + ")");
  }
  fs::remove(probe, ec);
  OutputDirectory out;
  out.dir_ = dir;
  for (const char* manifest : kManifests)
    for (std::string& f : ReadManifest(dir, manifest))
      if (std::find(out.previous_.begin(), out.previous_.end(), f) == out.previous_.end())
        out.previous_.push_back(std::move(f));
  return out;
}

void OutputDirectory::Wrote(const std::string& relative) {
  if (std::find(written_.begin(), written_.end(), relative) == written_.end())
    written_.push_back(relative);
}

std::vector<std::string> OutputDirectory::RemoveStale() {
  std::vector<std::string> removed;
  std::error_code ec;
  const std::set<std::string> keep(written_.begin(), written_.end());
  std::set<fs::path> dirs_of_ours{fs::path()};  // relative directories that held our files
  std::set<std::string> names_of_ours{"trajectory.csv", "summary.json", "preflight.json",
                                      "report.md", ".forcesync-probe"};
  for (const std::vector<std::string>* list : {&previous_, &written_})
    for (const std::string& f : *list) {
      dirs_of_ours.insert(fs::path(f).parent_path());
      names_of_ours.insert(fs::path(f).filename().string());
    }
  for (const std::string& f : previous_) {
    if (keep.count(f)) continue;
    const fs::path p = dir_ / f;
    const fs::file_status st = fs::symlink_status(p, ec);
    if (!fs::is_regular_file(st) && !fs::is_symlink(st)) continue;
    if (fs::remove(p, ec)) removed.push_back(f);
  }
  // Temporaries of our atomic writes whose process is gone (a SIGKILL mid-write, a crash).
  for (const fs::path& sub : dirs_of_ours) {
    const fs::path d = dir_ / sub;
    if (!fs::is_directory(d, ec)) continue;
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string file = it->path().filename().string();
      bool ours = false;
      for (const std::string& name : names_of_ours)
        ours = ours || ProcessGone(TemporaryPid(file, name)) ||
               (name == "trajectory.csv" && file == "trajectory.csv.tmp");
      if (!ours || !it->is_regular_file(ec)) continue;
      const fs::path relative = sub / file;
      if (fs::remove(it->path(), ec)) removed.push_back(relative.string());
    }
  }
  // Subdirectories left empty by the removal (never the output directory itself).
  for (const fs::path& sub : dirs_of_ours) {
    if (sub.empty()) continue;
    bool rewritten = false;
    for (const std::string& f : written_) rewritten = rewritten || fs::path(f).parent_path() == sub;
    if (!rewritten && fs::is_empty(dir_ / sub, ec) && !ec) fs::remove(dir_ / sub, ec);
  }
  return removed;
}

}  // namespace forcesync::study
