#pragma once

#include <concepts>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace forcesync::analysis {

/// Builds a Markdown (CommonMark + GitHub tables) report block by block — headings, paragraphs,
/// tables, image links, code blocks — and writes it atomically (temporary file + rename; on failure
/// std::runtime_error names the path and nothing is half-written).
///
/// Tables: a header row and rows of cells; a cell is text or a number. Numbers are formatted with
/// the table's NumberFormat (default 4 significant digits, "%.4g"); ±inf and NaN print as "inf",
/// "-inf", "NaN". Columns whose body cells are all numbers are right-aligned. '|' in text is
/// escaped, newlines become spaces; a bool prints "yes"/"no".
///
///   MarkdownReport r;
///   r.AddHeading(1, "Point-to-point case").AddParagraph("x_h = 0.25 m, γ = 0.01.");
///   r.AddTable({"method", "f(0) [N]", "t(|f|<0.1 N) [s]"},
///              {{"impedance", -2.577, 9.7}, {"adaptive", -2.577, 6.0}});
///   r.AddImage("force", "fig5.png");
///   r.WriteTo("report.md");
class MarkdownReport {
 public:
  /// One table cell: text, or a number formatted by the table.
  class Cell {
   public:
    Cell(std::string text) : text_(std::move(text)) {}  // NOLINT(google-explicit-constructor)
    Cell(const char* text) : text_(text) {}             // NOLINT(google-explicit-constructor)
    Cell(std::string_view text) : text_(text) {}        // NOLINT(google-explicit-constructor)
    Cell(bool value) : text_(value ? "yes" : "no") {}   // NOLINT(google-explicit-constructor)
    template <std::floating_point T>
    Cell(T value) : is_number_(true), value_(static_cast<double>(value)) {}  // NOLINT
    template <std::integral T>
    Cell(T value) : is_integer_(true), integer_(static_cast<long long>(value)) {}  // NOLINT
    bool is_number() const { return is_number_ || is_integer_; }
    /// The cell's text under `format` (numbers) or as given (text, escaped).
    std::string Format(char format, int precision) const;

   private:
    std::string text_;
    bool is_number_ = false;
    bool is_integer_ = false;
    double value_ = 0.0;
    long long integer_ = 0;
  };

  /// printf-style number format of a table: 'g' significant digits, 'f' fixed decimals,
  /// 'e' scientific; precision 0..17.
  struct NumberFormat {
    char style = 'g';
    int precision = 4;
  };

  /// `level` 1..6.
  MarkdownReport& AddHeading(int level, std::string_view text);
  MarkdownReport& AddParagraph(std::string_view text);
  /// A bullet list, one item per entry.
  MarkdownReport& AddBulletList(const std::vector<std::string>& items);
  /// Every row must have header.size() cells (std::invalid_argument naming the row otherwise).
  MarkdownReport& AddTable(const std::vector<std::string>& header,
                           const std::vector<std::vector<Cell>>& rows, NumberFormat format);
  /// The same with the default format (4 significant digits).
  MarkdownReport& AddTable(const std::vector<std::string>& header,
                           const std::vector<std::vector<Cell>>& rows);
  /// ![alt](path); `path` is written as given (relative to the report, typically).
  MarkdownReport& AddImage(std::string_view alt, std::string_view path);
  /// A fenced code block (e.g. a command line, a config).
  MarkdownReport& AddCodeBlock(std::string_view code, std::string_view language = "");

  /// The document so far.
  const std::string& text() const { return text_; }
  /// Writes text() to `path` atomically.
  void WriteTo(const std::filesystem::path& path) const;

 private:
  void BeginBlock();
  std::string text_;
};

}  // namespace forcesync::analysis
