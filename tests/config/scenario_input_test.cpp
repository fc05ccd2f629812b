// The scenario file as input: a key given twice at any depth, and a path that is no readable
// file, are refused with the YAML path (the lines) or the file's path.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "config/scenario.h"
#include "config/yaml_reader.h"
#include "refusal.h"

namespace ipas::config {
namespace {

std::string LoadRefusal(const std::string& file) {
  try {
    LoadScenario(file);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ScenarioInput, DuplicateKeysAreRefusedWithThePathAndBothLines) {
  const struct {
    std::string yaml, message;
  } cases[] = {
      {"seed: 1\nname: x\nseed: 2\n",
       "seed: is given twice, at lines 1 and 3 (a key may appear once)"},
      {"grid: {n_r: 20, n_r: 30}\n",
       "grid.n_r: is given twice, at line 1, columns 8 and 17 (a key may appear once)"},
      {"sensors:\n  n_s: 3\n  noise_std: 0.1\n  n_s: 4\n",
       "sensors.n_s: is given twice, at lines 2 and 4 (a key may appear once)"},
      {"grid: {n_r: 20}\ngrid: {n_r: 20}\n",
       "grid: is given twice, at lines 1 and 2 (a key may appear once)"},
      {"kind: ipast\nfaults:\n  inject:\n    - {sensor: 1, tick: 5, kind: kill}\n"
       "    - {sensor: 1, tick: 5, kind: kill, tick: 6}\n",
       "faults.inject[1].tick: is given twice, at line 5, columns 19 and 40 (a key may appear "
       "once)"},
      {"kind: ipast\nsensors: {n_s: 2}\ndeployment:\n  hosts:\n"
       "    a: {processes: [field_sim, actor]}\n    a: {processes: [sensor 0, sensor 1]}\n",
       "deployment.hosts.a: is given twice, at lines 5 and 6 (a key may appear once)"},
  };
  for (const auto& c : cases) EXPECT_EQ(Refusal(c.yaml), c.message) << c.yaml;
  // The same scenario without the second key loads.
  EXPECT_EQ(ParseScenario("seed: 2\nname: x\n").seed, 2u);
}

class ScenarioFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/ipas_input_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_;
};

TEST_F(ScenarioFiles, ADirectoryIsRefusedNamingIt) {
  EXPECT_EQ(LoadRefusal(dir_), dir_ + ": is a directory, not a scenario file");
}

TEST_F(ScenarioFiles, AMissingOrUnopenableFileIsRefusedNamingItAndWhy) {
  EXPECT_EQ(LoadRefusal(dir_ + "/none.yaml"),
            dir_ + "/none.yaml: cannot open the file (No such file or directory)");
  // A file used as a directory: the system's reason, whoever runs the test (root reads anything).
  const std::string file = dir_ + "/s.yaml";
  std::ofstream(file) << "name: x\n";
  EXPECT_EQ(LoadRefusal(file + "/x.yaml"),
            file + "/x.yaml: cannot open the file (Not a directory)");
  EXPECT_EQ(LoadScenario(file).name, "x");
}

}  // namespace
}  // namespace ipas::config
