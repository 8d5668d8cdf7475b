#pragma once

#include <iosfwd>

namespace forcesync::study {

class RigDefinition;

enum class KeysFormat { kText, kMarkdown };

/// Prints every config key of `rig` (its key table: the shared keys, the registered laws' keys and
/// its own) with its default value, its allowed values, the laws that read it (and when: "nn",
/// "all; rk4"), the registered rigs that have it and its meaning: aligned columns (kText) or a
/// Markdown table (kMarkdown, the table docs/cli.md embeds; scripts/update_cli_docs.sh
/// regenerates it). Deprecated spellings are not listed (docs/cli.md, "Deprecations").
void PrintKeys(std::ostream& out, KeysFormat format, const RigDefinition& rig);

}  // namespace forcesync::study
