#pragma once

// What a config refuses: the message of SetValue(key, value) then Validate() on a copy of
// `config`, or "(accepted)". For the tests of the configs that take keys (the rig emulators').

#include <stdexcept>
#include <string>

namespace forcesync::test {

template <class Config>
std::string KeyRefusal(Config config, const std::string& key, const std::string& value) {
  try {
    config.SetValue(key, value);
    config.Validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace forcesync::test
