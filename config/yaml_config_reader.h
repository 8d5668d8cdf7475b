#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace forcesync::config {

/// One `key: value` of a YAML config file, flattened: nested maps join their keys with dots
/// (`human: {k_h: 60}` → "human.k_h"); `line` is 1-based.
struct YamlItem {
  std::string key;
  std::string value;
  int line = 0;
};

/// What a YAML config file may cost before it is read as keys. Every limit is checked on the raw
/// text and on yaml-cpp's event stream, before any node is built, so that a hostile file (an
/// alias bomb, a deep nest, a huge or endless file) is refused in bounded time and memory.
struct YamlLimits {
  std::size_t max_bytes = 1u << 20;  ///< the file's size [bytes]
  int max_depth = 16;                ///< nested maps (a config needs 3)
  /// Aliases may expand the document to at most expansion_factor × its size in bytes plus
  /// expansion_slack nodes (a node takes at least one byte of the file, so a file without aliases
  /// is always within it).
  double expansion_factor = 2.0;
  std::size_t expansion_slack = 1000;
};

/// Reads a YAML config file into flattened items (YamlItem), as the event stream of
/// YAML::Parser: one document that is a map of maps and scalars. Refused with UsageError, naming
/// the file and the line (and column, for syntax errors): a file that cannot be read or is larger
/// than YamlLimits::max_bytes; a syntax error (yaml-cpp's reason); maps nested deeper than
/// max_depth; an alias inside the node it names (a cycle) or aliases expanding beyond the limit;
/// a key given twice — in one map, or as the same dotted key in two places (both lines named); a
/// second document; a merge key (<<); a list; a key that is not a plain scalar; a key without a
/// value; a document that is not a map. An empty file (or only comments) gives no items.
///
/// Every YAML file any command reads goes through ReadText and CheckLimits (a config, a rig file,
/// a sweep file): the same refusals of what is not a regular file, the same size, depth, alias
/// and document limits, whatever is made of the content afterwards.
class YamlConfigReader {
 public:
  static std::vector<YamlItem> ReadFile(const std::string& file, const YamlLimits& limits = {});
  /// The same for text already in memory; `name` stands for the file in messages.
  static std::vector<YamlItem> Parse(std::string_view text, const std::string& name,
                                     const YamlLimits& limits = {});
  /// The bytes of `file`, opened without blocking: a directory, a FIFO, a device (/dev/zero) or
  /// a socket is refused before anything is read ("it is a FIFO; a config file must be a regular
  /// file"), and so is a file larger than limits.max_bytes (read at most one byte past it).
  /// Throws UsageError naming the file.
  static std::string ReadText(const std::string& file, const YamlLimits& limits = {});
  /// The limits on text already read, before any node is built: its size, the syntax, the
  /// nesting depth (maps and lists), a second document, alias cycles and the alias expansion
  /// budget. For a file whose content is then read another way (a sweep file, as YAML nodes).
  /// Throws UsageError "NAME:LINE:COLUMN: …".
  static void CheckLimits(std::string_view text, const std::string& name,
                          const YamlLimits& limits = {});
};

}  // namespace forcesync::config
