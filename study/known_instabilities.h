#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace forcesync::study {

/// A region of the settings where the docs show the paper's laws to be unstable (or on the edge),
/// found in a run's config before it starts (RigDefinition::KnownInstabilities): `forcesync
/// simulate` and `paper` print `message` as one warning line and summary.json lists it under
/// "known_instabilities". Only the paper's laws are judged: a run with a variant of the laws
/// (diagrams::RigConfig::ModifiedLaws) or a law the rig's docs do not cover is in none of them.
struct KnownInstability {
  std::string id;         ///< stable name, e.g. "arm-learning-long-run"
  std::string message;    ///< one line: the region, what happens there, what to do
  std::string reference;  ///< where the docs show it ("docs/controller_recipe.md §9")

  nlohmann::json ToJson() const;
};

}  // namespace forcesync::study
