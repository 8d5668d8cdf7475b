#include "apps/forcesync/cli_common.h"

#include <iostream>

#include "control/intention_law_registry.h"
#include "study/rig_definition.h"

namespace forcesync::cli {

std::string OneLine(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  bool space = false;
  for (char c : text) {
    if (c == '\n' || c == '\r' || c == '\t' || c == ' ') {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += c;
  }
  return out;
}

void PrintError(std::string_view message) {
  std::cerr << "forcesync: error: " << OneLine(message) << std::endl;
}

void PrintLive(const std::string& message) { std::cerr << message << std::endl; }

std::string RigFlagHelp() {
  std::string help = "The rig (default arm):";
  for (const std::string& name : study::RigRegistry::Global().Names())
    help += " " + name + " (" + std::string(study::RigRegistry::Global().Get(name).description()) +
            ");";
  help.back() = '.';
  return help;
}

std::string ControllerFlagHelp() {
  std::string names;
  for (const std::string& name : control::IntentionLawRegistry::Global().Names())
    names += (names.empty() ? "" : " | ") + name;
  return names + " (key run.controller)";
}

}  // namespace forcesync::cli
