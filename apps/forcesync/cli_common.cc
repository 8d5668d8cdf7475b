#include "apps/forcesync/cli_common.h"

#include <iostream>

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

}  // namespace forcesync::cli
