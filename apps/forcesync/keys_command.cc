#include "apps/forcesync/keys_command.h"

#include <iostream>
#include <memory>

#include "apps/forcesync/cli_common.h"
#include "study/key_table.h"
#include "study/rig_definition.h"

namespace forcesync::cli {

Command AddKeysCommand(CLI::App& app) {
  auto markdown = std::make_shared<bool>(false);
  auto rig = std::make_shared<std::string>("arm");
  Command c;
  c.app = app.add_subcommand(
      "keys", "Print every config key (for --set and --config) with its default and meaning");
  c.app->add_flag("--markdown", *markdown, "As a Markdown table");
  c.app->add_option("--rig", *rig, RigFlagHelp())->type_name("NAME");
  c.run = [markdown, rig](const std::vector<std::string>&) {
    study::PrintKeys(std::cout, *markdown ? study::KeysFormat::kMarkdown : study::KeysFormat::kText,
                     study::RigRegistry::Global().Get(*rig));
    return kExitOk;
  };
  return c;
}

}  // namespace forcesync::cli
