#!/usr/bin/env bash
# Regenerates the key tables of docs/cli.md from the program: the text between
#   <!-- generated: forcesync keys --markdown --rig R -->   and   <!-- end generated -->
# becomes the output of `forcesync keys --markdown --rig R` (R = arm, wrist). The table is the
# rigs' key tables (diagrams/loop_keys.cc and each rig's config: diagrams/arm_config.cc, diagrams/wrist_config.cc), so
# the docs cannot drift from the code: tests/apps (DocsCliMdIsTheKeysMarkdownOfBothRigs) fails
# when they differ. The build target `update_cli_docs` runs this script.
#
# Usage: bash scripts/update_cli_docs.sh [FORCESYNC_BINARY]   (default: build/apps/forcesync)
set -euo pipefail
cd "$(dirname "$0")/.."
binary="${1:-build/apps/forcesync}"
if [ ! -x "$binary" ]; then
  echo "update_cli_docs.sh: no forcesync at '$binary'; build it or pass its path" >&2
  exit 2
fi
doc=docs/cli.md
tmp="$(mktemp "$doc.XXXXXX")"
trap 'rm -f "$tmp"' EXIT
python3 - "$binary" "$doc" "$tmp" <<'PY'
import subprocess, sys
binary, doc, out = sys.argv[1:]
text = open(doc, encoding="utf-8").read()
for rig in ("arm", "wrist"):
    begin = f"<!-- generated: forcesync keys --markdown --rig {rig} -->\n"
    end = "<!-- end generated -->"
    a = text.find(begin)
    if a < 0:
        sys.exit(f"update_cli_docs.sh: {doc} has no '{begin.strip()}' marker")
    b = text.find(end, a)
    if b < 0:
        sys.exit(f"update_cli_docs.sh: {doc}: no '{end}' after the {rig} marker")
    table = subprocess.run([binary, "keys", "--markdown", "--rig", rig], check=True,
                           capture_output=True, text=True).stdout
    text = text[:a + len(begin)] + table + text[b:]
open(out, "w", encoding="utf-8").write(text)
PY
if cmp -s "$tmp" "$doc"; then
  echo "update_cli_docs.sh: $doc is up to date"
else
  mv "$tmp" "$doc"
  trap - EXIT
  echo "update_cli_docs.sh: regenerated the key tables of $doc"
fi
