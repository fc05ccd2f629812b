// libFuzzer target: config::ParseScenario on arbitrary bytes, which must refuse bad input with a
// message and never crash. The only acceptable outcomes are a scenario or a config::ConfigError;
// any other exception (uncaught: abort), a crash, a hang or undefined behaviour (ASan/UBSan) is a
// finding. An accepted scenario must pass config::CheckScenario (the options checks the loader
// applies as it reads) and round-trip: ScenarioToYaml of it parses again to the same YAML, and
// (kind: ipast) give the mission's tick counts without a throw: the checks must cover what
// ToTicks needs.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <exception>
#include <string>

#include "config/scenario.h"
#include "config/scenario_check.h"
#include "config/yaml_reader.h"
#include "ipas/ipast.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;  // scenarios are small; bigger inputs only slow the search
  const std::string text(reinterpret_cast<const char*>(data), size);
  ipas::config::Scenario s;
  try {
    s = ipas::config::ParseScenario(text, "fuzz.yaml");
  } catch (const ipas::config::ConfigError&) {
    return 0;  // refused with a message: fine
  }
  const ipas::util::OptionProblems problems = ipas::config::CheckScenario(s);
  if (!problems.empty()) {
    std::fprintf(stderr, "accepted scenario fails its check: %s: %s\n", problems[0].key.c_str(),
                 problems[0].message.c_str());
    std::abort();
  }
  if (s.kind == "ipast") {
    try {
      (void)ipas::ToTicks(s.ipast);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "accepted scenario has no tick counts: %s\n", e.what());
      std::abort();
    }
  }
  const std::string y = ipas::config::ScenarioToYaml(s);
  std::string y2;
  try {
    y2 = ipas::config::ScenarioToYaml(ipas::config::ParseScenario(y, "resolved.yaml"));
  } catch (const ipas::config::ConfigError& e) {
    std::fprintf(stderr, "accepted scenario does not re-parse: %s\n--- resolved:\n%s\n", e.what(),
                 y.c_str());
    std::abort();
  }
  if (y2 != y) {
    std::fprintf(stderr, "resolved scenario is not a fixed point\n--- first:\n%s\n--- second:\n%s\n",
                 y.c_str(), y2.c_str());
    std::abort();
  }
  return 0;
}
