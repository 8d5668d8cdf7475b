#include "config/yaml_config_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>

#include "config/usage_error.h"

namespace forcesync::config {
namespace {

/// YAML's spellings of infinity and NaN, in the form the config's SetValue reads.
std::string ScalarText(const std::string& s) {
  if (s == ".inf" || s == ".Inf" || s == ".INF" || s == "+.inf" || s == "+.Inf" || s == "+.INF")
    return "inf";
  if (s == "-.inf" || s == "-.Inf" || s == "-.INF") return "-inf";
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return "nan";
  return s;
}

/// yaml-cpp 0.7 accepts a quoted scalar that is still open at the end of the file when a line
/// break precedes the end ("a: 'open\n" reads as "open "), so that a forgotten quote silently
/// swallows the rest of the file. Given the offset of a scalar's event (its properties — anchor,
/// tag — come first), returns the offset of its opening quote if it is quoted and never closed,
/// or npos.
std::size_t UnclosedQuoteAt(std::string_view text, std::size_t pos) {
  std::size_t p = pos;
  // Skip the node's properties (&anchor, !tag) and the blanks, line breaks and comments after them.
  while (p < text.size() && (text[p] == '&' || text[p] == '!')) {
    while (p < text.size() && text[p] != ' ' && text[p] != '\t' && text[p] != '\n' &&
           text[p] != '\r')
      ++p;
    while (p < text.size()) {
      if (text[p] == ' ' || text[p] == '\t' || text[p] == '\n' || text[p] == '\r') {
        ++p;
      } else if (text[p] == '#') {
        while (p < text.size() && text[p] != '\n') ++p;
      } else {
        break;
      }
    }
  }
  if (p >= text.size() || (text[p] != '\'' && text[p] != '"')) return std::string_view::npos;
  const char quote = text[p];
  for (std::size_t i = p + 1; i < text.size(); ++i) {
    if (quote == '"' && text[i] == '\\') {
      ++i;  // an escape: the next character is not the end
    } else if (text[i] == quote) {
      if (quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
        ++i;  // '' is a quote inside a single-quoted scalar
      } else {
        return std::string_view::npos;
      }
    }
  }
  return p;
}

/// The first pass over the events: only what bounds the cost of reading the file — nesting
/// depth (maps and lists), the documents, aliases (a cycle, the expansion budget) — so that these
/// and syntax errors are reported before anything about the content, and before any expansion.
class LimitsHandler final : public YAML::EventHandler {
 public:
  LimitsHandler(const std::string& name, std::string_view text, const YamlLimits& limits)
      : name_(name), text_(text), limits_(limits) {
    budget_ = static_cast<double>(limits.expansion_slack) +
              limits.expansion_factor * static_cast<double>(text.size());
    // yaml-cpp's marks count from after a UTF-8 byte order mark; UTF-16 and UTF-32 files (a NUL
    // among the first bytes) are converted by yaml-cpp, so their offsets are not ours.
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") bom_ = 3;
    if (text_.substr(0, 4).find('\0') != std::string_view::npos) offsets_known_ = false;
  }
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1)
      Fail(mark, "a second YAML document (after '---'); a config file holds one document");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { Leaf(mark, anchor); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string&) override {
    if (offsets_known_ && mark.pos >= 0) {
      const std::size_t quote = UnclosedQuoteAt(text_, static_cast<std::size_t>(mark.pos) + bom_);
      if (quote != std::string_view::npos) {
        // The line and column of the opening quote, as yaml-cpp counts them (bytes, 1-based).
        const std::string_view before = text_.substr(bom_, quote - bom_);
        const std::size_t line_start = before.rfind('\n');
        const std::size_t line =
            static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
        const std::size_t column =
            line_start == std::string_view::npos ? before.size() : before.size() - line_start - 1;
        throw UsageError(name_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) +
                         ": YAML parse error: end of file inside a quoted scalar (the " +
                         (text_[quote] == '"' ? "double" : "single") +
                         " quote here is never closed)");
      }
    }
    Leaf(mark, anchor);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    for (const Open& o : open_)
      if (o.anchor == anchor && anchor != YAML::NullAnchor)
        Fail(mark, "an alias refers to a node that contains it (an alias cycle)");
    const auto it = weights_.find(anchor);
    Count(mark, it == weights_.end() ? 1.0 : it->second);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Begin(mark, anchor);
  }
  void OnSequenceEnd() override { End(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Begin(mark, anchor);
  }
  void OnMapEnd() override { End(); }

 private:
  struct Open {
    YAML::anchor_t anchor;
    double nodes_begin;
  };
  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& what) const {
    throw UsageError(name_ + ":" + std::to_string(mark.line + 1) + ":" +
                     std::to_string(mark.column + 1) + ": " + what);
  }
  void Count(const YAML::Mark& mark, double nodes) {
    nodes_ += nodes;
    if (nodes_ > budget_)
      Fail(mark, "aliases expand the document beyond " +
                     std::to_string(static_cast<long>(budget_)) + " nodes (" +
                     std::to_string(static_cast<long>(limits_.expansion_factor)) +
                     " per byte of the file, plus " + std::to_string(limits_.expansion_slack) +
                     "); refused before expanding it");
  }
  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Count(mark, 1);
    if (anchor != YAML::NullAnchor) weights_[anchor] = 1;
  }
  void Begin(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Count(mark, 1);
    if (static_cast<int>(open_.size()) >= limits_.max_depth)
      Fail(mark, "maps nested deeper than " + std::to_string(limits_.max_depth) +
                     " levels; a config needs at most 3");
    open_.push_back({anchor, nodes_});
  }
  void End() {
    const Open o = open_.back();
    open_.pop_back();
    if (o.anchor != YAML::NullAnchor) weights_[o.anchor] = nodes_ - o.nodes_begin + 1;
  }

  const std::string& name_;
  std::string_view text_;
  std::size_t bom_ = 0;
  bool offsets_known_ = true;
  const YamlLimits& limits_;
  double budget_ = 0, nodes_ = 0;
  int documents_ = 0;
  std::vector<Open> open_;
  std::unordered_map<YAML::anchor_t, double> weights_;
};

/// Builds the flattened items from the parser's events, checking every limit as the events come
/// (so that yaml-cpp's own recursion never gets deep, and no expansion is ever materialised beyond
/// the budget). Throws UsageError.
class FlatteningHandler final : public YAML::EventHandler {
 public:
  FlatteningHandler(const std::string& name, std::size_t bytes, const YamlLimits& limits)
      : name_(name), limits_(limits) {
    budget_nodes_ = static_cast<double>(limits.expansion_slack) +
                    limits.expansion_factor * static_cast<double>(bytes);
    // Expanded keys and values, in characters: the same factor, with room for dotted prefixes.
    budget_chars_ = 65536.0 + 8.0 * limits.expansion_factor * static_cast<double>(bytes);
  }

  std::vector<YamlItem> TakeItems() {
    // A dotted key written in two places ("a.b: 1" and "a: {b: 2}") is given twice too.
    std::unordered_map<std::string, int> first;
    for (const YamlItem& item : items_) {
      auto [it, inserted] = first.emplace(item.key, item.line);
      if (!inserted)
        Fail(item.line, "key '" + item.key + "' is given twice (first at line " +
                            std::to_string(it->second) + ")");
    }
    return std::move(items_);
  }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1)
      Fail(mark.line + 1, "a second YAML document (after '---'); a config file holds one document");
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t /*anchor*/) override {
    CountNode(mark, 1);
    if (stack_.empty()) {
      root_seen_ = true;  // an empty document
      return;
    }
    Frame& f = stack_.back();
    if (f.expect_key) Fail(mark.line + 1, "a key must be a plain name (found an empty key)");
    Fail(f.key_line, "key '" + Join(f.prefix, f.key) + "' has no value");
  }

  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const int line = mark.line + 1;
    if (stack_.empty()) Fail(line, "expected a map of config keys (key: value), found an alias");
    Frame& f = stack_.back();
    if (f.expect_key) Fail(line, "a key must be a plain name, not an alias");
    for (const Frame& open : stack_)
      if (open.anchor == anchor && anchor != YAML::NullAnchor)
        Fail(line, "alias of key '" + Join(f.prefix, f.key) +
                       "' refers to a node that contains it (an alias cycle)");
    const auto it = anchors_.find(anchor);
    if (it == anchors_.end()) Fail(line, "alias of an unknown anchor");
    const Anchored& a = it->second;
    CountNode(mark, a.nodes);
    const std::string key = Join(f.prefix, f.key);
    if (a.is_scalar) {
      AddItem({key, a.value, f.key_line});
    } else {
      for (const YamlItem& sub : a.items) AddItem({key + "." + sub.key, sub.value, sub.line});
    }
    f.expect_key = true;
  }

  void OnScalar(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                const std::string& value) override {
    CountNode(mark, 1);
    const int line = mark.line + 1;
    if (stack_.empty()) {
      root_seen_ = true;
      Fail(line, "expected a map of config keys (key: value), found a scalar");
    }
    Frame& f = stack_.back();
    if (f.expect_key) {
      if (value == "<<")
        Fail(line,
             "merge keys (<<) are not supported; write each key, or use an alias as a "
             "value");
      if (value.empty()) Fail(line, "a key must be a plain name (found an empty key)");
      const auto [seen, inserted] = f.keys.emplace(value, line);
      if (!inserted)
        Fail(line, "key '" + Join(f.prefix, value) +
                       "' is given twice in this map (first at line " +
                       std::to_string(seen->second) + ")");
      f.key = value;
      f.key_line = line;
      f.expect_key = false;
      return;
    }
    const std::string text = ScalarText(value);
    AddItem({Join(f.prefix, f.key), text, f.key_line});
    if (anchor != YAML::NullAnchor) anchors_[anchor] = Anchored{true, text, {}, 1};
    f.expect_key = true;
  }

  void OnSequenceStart(const YAML::Mark& mark, const std::string& /*tag*/,
                       YAML::anchor_t /*anchor*/, YAML::EmitterStyle::value /*style*/) override {
    CountNode(mark, 1);
    const int line = mark.line + 1;
    if (stack_.empty()) Fail(line, "expected a map of config keys (key: value), found a list");
    const Frame& f = stack_.back();
    if (f.expect_key) Fail(line, "a key must be a plain name, not a list");
    Fail(f.key_line, "key '" + Join(f.prefix, f.key) +
                         "': lists are not supported; give each component its own key "
                         "(e.g. inner.K1, inner.K2)");
  }
  void OnSequenceEnd() override {}

  void OnMapStart(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value /*style*/) override {
    CountNode(mark, 1);
    const int line = mark.line + 1;
    Frame frame;
    frame.anchor = anchor;
    frame.items_begin = items_.size();
    frame.nodes_begin = nodes_;
    if (stack_.empty()) {
      root_seen_ = true;
    } else {
      Frame& parent = stack_.back();
      if (parent.expect_key) Fail(line, "a key must be a plain name, not a map");
      frame.prefix = Join(parent.prefix, parent.key);
    }
    if (static_cast<int>(stack_.size()) >= limits_.max_depth)
      Fail(line, mark.column + 1,
           "maps nested deeper than " + std::to_string(limits_.max_depth) + " levels (key '" +
               frame.prefix + "'); a config needs at most 3");
    stack_.push_back(std::move(frame));
  }

  void OnMapEnd() override {
    Frame done = std::move(stack_.back());
    stack_.pop_back();
    if (done.anchor != YAML::NullAnchor) {
      Anchored a;
      a.is_scalar = false;
      a.nodes = nodes_ - done.nodes_begin;
      const std::size_t strip = done.prefix.empty() ? 0 : done.prefix.size() + 1;
      for (std::size_t i = done.items_begin; i < items_.size(); ++i)
        a.items.push_back({items_[i].key.substr(strip), items_[i].value, items_[i].line});
      anchors_[done.anchor] = std::move(a);
    }
    if (!stack_.empty()) stack_.back().expect_key = true;
  }

 private:
  struct Frame {
    std::string prefix;  ///< the dotted key of this map ("" at the root)
    bool expect_key = true;
    std::string key;  ///< the key whose value comes next
    int key_line = 0;
    std::map<std::string, int> keys;  ///< keys of this map and their lines
    YAML::anchor_t anchor = YAML::NullAnchor;
    std::size_t items_begin = 0;
    double nodes_begin = 0;
  };
  struct Anchored {
    bool is_scalar = true;
    std::string value;            ///< a scalar's text
    std::vector<YamlItem> items;  ///< a map's items, keys relative to it
    double nodes = 1;             ///< what one alias of it expands to
  };

  static std::string Join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }

  [[noreturn]] void Fail(int line, const std::string& what) const {
    throw UsageError(name_ + ":" + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void Fail(int line, int column, const std::string& what) const {
    throw UsageError(name_ + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                     what);
  }

  void CountNode(const YAML::Mark& mark, double nodes) {
    nodes_ += nodes;
    if (nodes_ > budget_nodes_)
      Fail(mark.line + 1, mark.column + 1,
           "aliases expand the document beyond " +
               std::to_string(static_cast<long>(budget_nodes_)) + " nodes (" +
               std::to_string(static_cast<long>(limits_.expansion_factor)) +
               " per byte of the file, plus " + std::to_string(limits_.expansion_slack) +
               "); refused before expanding it");
  }

  void AddItem(YamlItem item) {
    chars_ += static_cast<double>(item.key.size() + item.value.size());
    if (chars_ > budget_chars_)
      Fail(item.line, "aliases expand the document beyond " +
                          std::to_string(static_cast<long>(budget_chars_)) +
                          " characters of keys and values; refused before expanding it");
    items_.push_back(std::move(item));
  }

  const std::string& name_;
  const YamlLimits& limits_;
  double budget_nodes_ = 0, budget_chars_ = 0;
  double nodes_ = 0, chars_ = 0;
  int documents_ = 0;
  bool root_seen_ = false;
  std::vector<Frame> stack_;
  std::unordered_map<YAML::anchor_t, Anchored> anchors_;
  std::vector<YamlItem> items_;
};

}  // namespace

namespace {

/// yaml-cpp's exceptions as UsageError "NAME:LINE:COLUMN: YAML parse error: …".
template <class Read>
auto Translated(const std::string& name, Read&& read) {
  try {
    return read();
  } catch (const YAML::ParserException& e) {
    throw UsageError(name + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": YAML parse error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw UsageError(name + ": YAML error: " + e.what());
  }
}

}  // namespace

void YamlConfigReader::CheckLimits(std::string_view text, const std::string& name,
                                   const YamlLimits& limits) {
  if (text.size() > limits.max_bytes)
    throw UsageError(name + ": the file has " + std::to_string(text.size()) +
                     " bytes; a config file may have at most " + std::to_string(limits.max_bytes));
  // The handler refuses a second document when it starts; the loop reads to the end so that one
  // is seen.
  Translated(name, [&] {
    std::istringstream in{std::string(text)};
    YAML::Parser parser(in);
    LimitsHandler limits_handler(name, text, limits);
    while (parser.HandleNextDocument(limits_handler)) {
    }
    return 0;
  });
}

std::vector<YamlItem> YamlConfigReader::Parse(std::string_view text, const std::string& name,
                                              const YamlLimits& limits) {
  // Pass 1: syntax and the limits, before anything about the content.
  CheckLimits(text, name, limits);
  // Pass 2: the keys and values, within limits already known to hold.
  return Translated(name, [&] {
    std::istringstream in{std::string(text)};
    YAML::Parser parser(in);
    FlatteningHandler handler(name, text.size(), limits);
    while (parser.HandleNextDocument(handler)) {
    }
    return handler.TakeItems();
  });
}

std::string YamlConfigReader::ReadText(const std::string& file, const YamlLimits& limits) {
  // Opened without blocking and checked on the descriptor: a FIFO, a device (/dev/zero) or a
  // directory is refused at once, before anything is read, and nothing is raced between a check
  // of the path and the open.
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw UsageError("cannot read config '" + file + "': " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    throw UsageError("cannot read config '" + file + "': " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw UsageError("cannot read config '" + file + "': it is " +
                     (S_ISDIR(st.st_mode)    ? "a directory"
                      : S_ISFIFO(st.st_mode) ? "a FIFO"
                      : S_ISCHR(st.st_mode)  ? "a character device"
                      : S_ISBLK(st.st_mode)  ? "a block device"
                      : S_ISSOCK(st.st_mode) ? "a socket"
                                             : "not a regular file") +
                     "; a config file must be a regular file");
  if (static_cast<std::uint64_t>(st.st_size) > limits.max_bytes)
    throw UsageError(file + ": the file is larger than " + std::to_string(limits.max_bytes) +
                     " bytes, the most a config file may have");
  // Read at most one byte past the limit: a file that grows while it is read is still bounded.
  std::string text;
  char buffer[65536];
  while (text.size() <= limits.max_bytes) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw UsageError("cannot read config '" + file + "': " + std::strerror(errno));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  if (text.size() > limits.max_bytes)
    throw UsageError(file + ": the file is larger than " + std::to_string(limits.max_bytes) +
                     " bytes, the most a config file may have");
  return text;
}

std::vector<YamlItem> YamlConfigReader::ReadFile(const std::string& file,
                                                 const YamlLimits& limits) {
  return Parse(ReadText(file, limits), file, limits);
}

}  // namespace forcesync::config
