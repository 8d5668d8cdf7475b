#include "config/config_request.h"

#include <cctype>

#include "config/renamed_keys.h"
#include "config/usage_error.h"
#include "config/yaml_config_reader.h"

namespace forcesync::config {

std::pair<std::string, std::string> SplitAssignment(std::string_view text,
                                                    std::string_view example) {
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw UsageError("--set '" + std::string(text) + "': expected KEY=VALUE (e.g. --set " +
                     std::string(example) + ")");
  return {std::string(text.substr(0, eq)), std::string(text.substr(eq + 1))};
}

KeyOrigins ApplyConfigRequest(const ConfigRequest& request, const KeySetter& set) {
  KeyOrigins out;
  // Where the YAML file set each canonical key (its spelling and line), to refuse one key under
  // two spellings there: the reader already refuses one spelling twice.
  std::map<std::string, std::pair<std::string, int>> yaml_spelling;
  auto apply = [&](const std::string& key, const std::string& value, const std::string& where,
                   int yaml_line) {
    const std::string canonical(CanonicalKey(key));
    for (const std::string& forbidden : request.forbidden_keys)
      if (canonical == CanonicalKey(forbidden))
        throw UsageError(where + ": key '" + key +
                         "' cannot be set here: " + request.forbidden_reason);
    if (yaml_line > 0) {
      const auto [it, inserted] = yaml_spelling.emplace(canonical, std::pair{key, yaml_line});
      if (!inserted)
        throw UsageError(where + ": key '" + key + "' is given twice (first at line " +
                         std::to_string(it->second.second) + " as '" + it->second.first +
                         "'; both name '" + canonical + "')");
    }
    KeyAssignment done;
    try {
      done = set(key, value);
    } catch (const UsageError&) {
      throw;
    } catch (const std::exception& e) {
      throw UsageError(where + ": " + e.what());
    }
    if (!done.warning.empty()) out.warnings.push_back(where + ": " + done.warning);
    out.where[done.key.empty() ? canonical : done.key] = where;
  };
  if (!request.config_file.empty() || !request.config_text.empty()) {
    const std::string name = request.config_file.empty() ? "<config>" : request.config_file;
    const std::vector<YamlItem> items = request.config_text.empty()
                                            ? YamlConfigReader::ReadFile(request.config_file)
                                            : YamlConfigReader::Parse(request.config_text, name);
    for (const YamlItem& item : items)
      apply(item.key, item.value, name + ":" + std::to_string(item.line), item.line);
  }
  for (const FlagValue& f : request.flags) apply(f.key, f.value, f.flag + " " + f.value, 0);
  for (const std::string& s : request.sets) {
    const auto [key, value] = SplitAssignment(s);
    apply(key, value, "--set " + s, 0);
  }
  return out;
}

namespace {

/// Whether `key` occurs in `message` as a whole word (not inside a longer dotted key).
bool MentionsKey(const std::string& message, const std::string& key) {
  auto part = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
  };
  for (size_t at = message.find(key); at != std::string::npos; at = message.find(key, at + 1)) {
    const size_t end = at + key.size();
    const bool starts = at == 0 || !part(message[at - 1]);
    // A dot after the key ends a sentence only if nothing key-like follows it.
    const bool ends =
        end == message.size() || !part(message[end]) ||
        (message[end] == '.' && (end + 1 == message.size() || message[end + 1] == ' '));
    if (starts && ends) return true;
  }
  return false;
}

}  // namespace

std::string WithOrigins(const std::string& message,
                        const std::map<std::string, std::string>& where) {
  // The key the message is about ("human.k_h = -1 is out …"): the longest set key that the message
  // starts with.
  std::string lead;
  for (const auto& [key, at] : where)
    if (message.size() > key.size() && message.compare(0, key.size(), key) == 0 &&
        (message[key.size()] == ' ' || message[key.size()] == ':') && key.size() > lead.size())
      lead = key;
  // Nested settings are reported by their own name ("arm: TwoLinkArmParameters: l1 = -1 …").
  if (lead.empty())
    for (const auto& [key, at] : where) {
      const size_t dot = key.rfind('.');
      if (dot == std::string::npos) continue;
      std::string needle = " ";  // appended: GCC 12's -Wrestrict misfires on operator+ here
      needle += key.substr(dot + 1);
      needle += " = ";
      if (message.find(needle) != std::string::npos) lead = key;
    }
  std::string where_set;
  if (!lead.empty()) where_set = "set by " + where.at(lead);
  // Every other set key the message names, so that it says which key set which value.
  for (const auto& [key, at] : where)
    if (key != lead && MentionsKey(message, key))
      where_set += (where_set.empty() ? "" : "; ") + key + " set by " + at;
  return where_set.empty() ? message : message + " (" + where_set + ")";
}

}  // namespace forcesync::config
