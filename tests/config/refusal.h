// The loader's refusal of a scenario text, for the config tests: its message, or "(accepted)".
#pragma once

#include <string>

#include "config/scenario.h"
#include "config/yaml_reader.h"

namespace ipas::config {

inline std::string Refusal(const std::string& yaml) {
  try {
    ParseScenario(yaml, "bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace ipas::config
