#include "analysis/markdown_report.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "analysis/atomic_file.h"

namespace forcesync::analysis {
namespace {

std::string OneLine(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) out += (c == '\n' || c == '\r') ? ' ' : c;
  return out;
}

std::string EscapeCell(std::string_view text) {
  std::string out;
  for (char c : OneLine(text)) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string MarkdownReport::Cell::Format(char format, int precision) const {
  if (is_integer_) return std::to_string(integer_);
  if (!is_number_) return EscapeCell(text_);
  if (std::isnan(value_)) return "NaN";
  if (std::isinf(value_)) return value_ > 0 ? "inf" : "-inf";
  const char spec[] = {'%', '.', '*', format, '\0'};
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, spec, precision, value_);
  return buffer;
}

void MarkdownReport::BeginBlock() {
  if (!text_.empty()) text_ += "\n";
}

MarkdownReport& MarkdownReport::AddHeading(int level, std::string_view text) {
  if (level < 1 || level > 6)
    throw std::invalid_argument("MarkdownReport: heading level " + std::to_string(level) +
                                " for '" + std::string(text) + "' is outside 1..6");
  BeginBlock();
  text_ += std::string(static_cast<size_t>(level), '#') + " " + OneLine(text) + "\n";
  return *this;
}

MarkdownReport& MarkdownReport::AddParagraph(std::string_view text) {
  BeginBlock();
  text_ += text;
  if (text_.empty() || text_.back() != '\n') text_ += "\n";
  return *this;
}

MarkdownReport& MarkdownReport::AddBulletList(const std::vector<std::string>& items) {
  BeginBlock();
  for (const std::string& item : items) text_ += "- " + OneLine(item) + "\n";
  return *this;
}

MarkdownReport& MarkdownReport::AddTable(const std::vector<std::string>& header,
                                         const std::vector<std::vector<Cell>>& rows,
                                         NumberFormat format) {
  if (header.empty()) throw std::invalid_argument("MarkdownReport: a table needs a header");
  if (format.style != 'g' && format.style != 'f' && format.style != 'e')
    throw std::invalid_argument(std::string("MarkdownReport: number format '") + format.style +
                                "' is not one of 'g', 'f', 'e'");
  if (format.precision < 0 || format.precision > 17)
    throw std::invalid_argument("MarkdownReport: precision " + std::to_string(format.precision) +
                                " is outside 0..17");
  for (size_t r = 0; r < rows.size(); ++r)
    if (rows[r].size() != header.size())
      throw std::invalid_argument("MarkdownReport: table row " + std::to_string(r) + " has " +
                                  std::to_string(rows[r].size()) + " cells but the header has " +
                                  std::to_string(header.size()));
  BeginBlock();
  // Appends piece by piece (GCC 12 warns falsely on chains of std::string operator+ here).
  std::string line = "|", rule = "|";
  for (size_t c = 0; c < header.size(); ++c) {
    bool numeric = !rows.empty();
    for (const auto& row : rows) numeric = numeric && row[c].is_number();
    line.append(" ").append(EscapeCell(header[c])).append(" |");
    rule.append(numeric ? " ---: |" : " --- |");
  }
  text_.append(line).append("\n").append(rule).append("\n");
  for (const auto& row : rows) {
    text_.append("|");
    for (const Cell& cell : row)
      text_.append(" ").append(cell.Format(format.style, format.precision)).append(" |");
    text_.append("\n");
  }
  return *this;
}

MarkdownReport& MarkdownReport::AddTable(const std::vector<std::string>& header,
                                         const std::vector<std::vector<Cell>>& rows) {
  return AddTable(header, rows, NumberFormat{});
}

MarkdownReport& MarkdownReport::AddImage(std::string_view alt, std::string_view path) {
  BeginBlock();
  std::string target(path);
  if (target.find_first_of(" ()<>") != std::string::npos) target = "<" + target + ">";
  std::string escaped_alt;
  for (char c : OneLine(alt)) {
    if (c == '[' || c == ']') escaped_alt += '\\';
    escaped_alt += c;
  }
  text_ += "![" + escaped_alt + "](" + target + ")\n";
  return *this;
}

MarkdownReport& MarkdownReport::AddCodeBlock(std::string_view code, std::string_view language) {
  BeginBlock();
  text_ += "```" + std::string(language) + "\n" + std::string(code);
  if (code.empty() || code.back() != '\n') text_ += "\n";
  text_ += "```\n";
  return *this;
}

void MarkdownReport::WriteTo(const std::filesystem::path& path) const {
  AtomicFile::Write(path, text_, "MarkdownReport");
}

}  // namespace forcesync::analysis
