#include "study/sweep_journal.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "study/run_output.h"
#include "study/run_verdict.h"
#include "study/usage_error.h"

namespace forcesync::study {
namespace {

std::string Header(const std::string& fingerprint, size_t columns) {
  return "# forcesync sweep journal plan=" + fingerprint + " columns=" + std::to_string(columns);
}

std::string ReadWhole(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool IsVerdict(const SweepRow& row, size_t column) {
  if (column >= row.fields.size()) return false;
  try {
    ParseVerdict(row.fields[column]);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

}  // namespace

unsigned SweepJournal::Crc32(const std::string& text) {
  static const std::array<unsigned, 256> table = [] {
    std::array<unsigned, 256> t{};
    for (unsigned i = 0; i < 256; ++i) {
      unsigned c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  unsigned crc = 0xFFFFFFFFu;
  for (unsigned char ch : text) crc = table[(crc ^ ch) & 0xFF] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

std::string SweepJournal::Line(const SweepRow& row) {
  const std::string csv = row.CsvLine();
  return csv + Printf(",%08x\n", Crc32(csv));
}

SweepJournal::SweepJournal(const std::filesystem::path& file, const std::string& fingerprint,
                           size_t columns)
    : path_(file) {
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  if (ec) throw UsageError("cannot create '" + file.parent_path().string() + "': " + ec.message());
  fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0666);
  if (fd_ < 0)
    throw UsageError("cannot open journal '" + file.string() + "': " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw UsageError("journal '" + file.string() +
                     "' is being written by another forcesync process (one process per shard)");
  }
  const std::string existing = ReadWhole(file);
  std::string prefix;
  if (existing.empty()) {
    prefix = Header(fingerprint, columns) + "\n";
  } else {
    const std::string first = existing.substr(0, existing.find('\n'));
    if (first != Header(fingerprint, columns)) {
      ::close(fd_);
      fd_ = -1;
      throw UsageError("journal '" + file.string() + "' belongs to another sweep ('" + first +
                       "'; this one is plan=" + fingerprint + ")");
    }
    // End a torn last line with a mark after its checksum field, so that it stays invalid even
    // when only its newline was missing.
    if (existing.back() != '\n') prefix = " (torn)\n";
  }
  if (!prefix.empty() &&
      ::write(fd_, prefix.data(), prefix.size()) != static_cast<ssize_t>(prefix.size())) {
    ::close(fd_);
    fd_ = -1;
    throw UsageError("cannot write journal '" + file.string() + "': " + std::strerror(errno));
  }
}

SweepJournal::~SweepJournal() {
  if (fd_ >= 0) ::close(fd_);  // also releases the lock
}

void SweepJournal::Append(const SweepRow& row) {
  const std::string line = Line(row);
  std::lock_guard<std::mutex> lock(mutex_);
  size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw std::runtime_error("cannot append to journal '" + path_.string() +
                               "': " + std::strerror(errno));
    done += static_cast<size_t>(n);
  }
}

void SweepJournal::ParseText(const std::string& text, const std::string& fingerprint,
                             size_t columns, long total, std::vector<SweepRow>* rows,
                             JournalReadReport* report, std::optional<size_t> verdict_column) {
  JournalReadReport ignored;
  JournalReadReport& r = report ? *report : ignored;
  size_t begin = 0;
  bool header_seen = false;
  while (begin < text.size()) {
    const size_t end = text.find('\n', begin);
    if (end == std::string::npos) {  // no newline: a line cut off while being written
      ++r.torn_lines;
      break;
    }
    const std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    if (!header_seen) {
      if (line != Header(fingerprint, columns)) return;  // another plan's journal
      header_seen = true;
      continue;
    }
    if (line.empty()) continue;
    const size_t comma = line.rfind(',');
    SweepRow row;
    if (comma == std::string::npos || line.size() - comma != 9 ||
        Printf("%08x", Crc32(line.substr(0, comma))) != line.substr(comma + 1) ||
        !SweepRow::ParseCsvLine(line.substr(0, comma), columns, &row) || row.index >= total ||
        (verdict_column && !IsVerdict(row, *verdict_column))) {
      ++r.torn_lines;
      continue;
    }
    ++r.rows;
    rows->push_back(std::move(row));
  }
}

std::vector<SweepRow> SweepJournal::Merge(std::vector<SweepRow> rows, JournalReadReport* report) {
  std::stable_sort(rows.begin(), rows.end(),
                   [](const SweepRow& a, const SweepRow& b) { return a.index < b.index; });
  std::vector<SweepRow> out;
  for (SweepRow& row : rows) {
    if (!out.empty() && out.back().index == row.index) {
      if (report) (out.back().fields == row.fields ? report->duplicates : report->conflicts)++;
      continue;
    }
    out.push_back(std::move(row));
  }
  return out;
}

std::vector<SweepRow> SweepJournal::ReadAll(const std::filesystem::path& journal_dir,
                                            const std::string& fingerprint, size_t columns,
                                            long total, JournalReadReport* report,
                                            std::optional<size_t> verdict_column) {
  std::vector<SweepRow> rows;
  std::error_code ec;
  if (!std::filesystem::is_directory(journal_dir, ec)) return rows;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(journal_dir, ec))
    if (entry.path().extension() == ".csv") files.push_back(entry.path());
  std::sort(files.begin(), files.end());  // a deterministic order for "the first is kept"
  for (const auto& file : files) {
    if (report) ++report->files;
    ParseText(ReadWhole(file), fingerprint, columns, total, &rows, report, verdict_column);
  }
  return Merge(std::move(rows), report);
}

}  // namespace forcesync::study
