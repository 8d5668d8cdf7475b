#include "study/key_table.h"

#include <algorithm>
#include <ostream>
#include <string>
#include <vector>

#include "study/rig_definition.h"

namespace forcesync::study {
namespace {

/// One row of the table: the key's info and the rigs whose config has it.
struct Row {
  std::string key, value, allowed, used_by, rigs, help;
};

std::string Escape(const std::string& text) {
  std::string escaped;
  for (char c : text) escaped += c == '|' ? std::string("\\|") : std::string(1, c);
  return escaped;
}

void Print(std::ostream& out, KeysFormat format, const std::vector<Row>& rows) {
  if (format == KeysFormat::kMarkdown) {
    out << "| key | default | allowed | used by | rigs | meaning |\n"
           "|---|---|---|---|---|---|\n";
    for (const Row& r : rows)
      out << "| `" << r.key << "` | " << Escape(r.value.empty() ? "(empty)" : r.value) << " | "
          << Escape(r.allowed) << " | " << Escape(r.used_by) << " | " << r.rigs << " | "
          << Escape(r.help) << " |\n";
    return;
  }
  size_t widths[5] = {3, 7, 7, 7, 4};
  for (const Row& r : rows) {
    widths[0] = std::max(widths[0], r.key.size());
    widths[1] = std::max(widths[1], r.value.size());
    widths[2] = std::max(widths[2], r.allowed.size());
    widths[3] = std::max(widths[3], r.used_by.size());
    widths[4] = std::max(widths[4], r.rigs.size());
  }
  auto pad = [](const std::string& s, size_t w) { return s + std::string(w - s.size() + 2, ' '); };
  out << pad("KEY", widths[0]) << pad("DEFAULT", widths[1]) << pad("ALLOWED", widths[2])
      << pad("USED BY", widths[3]) << pad("RIGS", widths[4]) << "MEANING\n";
  for (const Row& r : rows)
    out << pad(r.key, widths[0]) << pad(r.value, widths[1]) << pad(r.allowed, widths[2])
        << pad(r.used_by, widths[3]) << pad(r.rigs, widths[4]) << r.help << '\n';
}

}  // namespace

void PrintKeys(std::ostream& out, KeysFormat format, const RigDefinition& rig) {
  // The registered rigs' configs, to say which of them have each key.
  std::vector<std::unique_ptr<diagrams::RigConfig>> all;
  for (const std::string& name : RigRegistry::Global().Names())
    all.push_back(RigRegistry::Global().Get(name).NewConfig());
  const std::unique_ptr<diagrams::RigConfig> config = rig.NewConfig();
  std::vector<Row> rows;
  for (const config::KeyInfo& k : config->KeyInfos()) {
    std::string rigs;
    for (const auto& other : all)
      if (other->Keys().Has(k.key))
        rigs += (rigs.empty() ? "" : ", ") + std::string(other->rig_name());
    if (rigs.empty()) rigs = std::string(rig.name());  // a rig that is not registered
    rows.push_back(
        {k.key, k.required ? "(required)" : k.value, k.allowed, k.used_by, rigs, k.help});
  }
  Print(out, format, rows);
}

}  // namespace forcesync::study
