#include "security_setup.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "launcher.h"
#include "transport/mission.h"

#ifndef IPAS_SOURCE_DIR
#define IPAS_SOURCE_DIR "."
#endif

namespace ipas::cli {

namespace {

// Whether a role's permissions document grants the mission partitions ("ipas_*").
bool AllowsMissionPartitions(const std::string& permissions_xml) {
  std::ifstream f(permissions_xml);
  std::stringstream text;
  text << f.rdbuf();
  return text.str().find("<partition>" + transport::MissionPartition(transport::kAnyMission) +
                         "</partition>") != std::string::npos;
}

}  // namespace

void EnsureSecurityCredentials(const config::Scenario& sc) {
  if (!sc.security.enabled) return;
  const std::string& dir = sc.security.dir;
  namespace fs = std::filesystem;
  auto have = [&](const std::string& role) {
    for (const char* f : {"cert.pem", "key.pem", "permissions.p7s"})
      if (!fs::exists(dir + "/" + role + "/" + f)) return false;
    return AllowsMissionPartitions(dir + "/" + role + "/permissions.xml");
  };
  bool complete = fs::exists(dir + "/ca_cert.pem") && fs::exists(dir + "/governance.p7s") &&
                  have("field_sim") && have("actor") && have("monitor");
  for (int k = 0; complete && k < sc.ipas.n_s; ++k) complete = have("sensor_" + std::to_string(k));
  if (complete) return;
  const char* env = std::getenv("IPAS_MAKE_SECURITY");
  const std::string script = env != nullptr && env[0] != '\0'
                                 ? env
                                 : std::string(IPAS_SOURCE_DIR) + "/tools/make_security";
  std::printf("security: making the DDS-Security credentials in %s (%s)\n", dir.c_str(),
              script.c_str());
  std::fflush(stdout);
  ProcessSpec s;
  s.name = "make_security";
  s.argv = {script, dir, "--sensors", std::to_string(sc.ipas.n_s)};
  ProcessGroup g;
  if (!g.Start(s)) throw std::runtime_error("security: cannot run " + script);
  const std::vector<int> rc = g.WaitAll(std::chrono::seconds(120));
  if (rc.empty() || rc[0] != 0)
    throw std::runtime_error("security: " + script + " " + dir + " failed (exit " +
                             std::to_string(rc.empty() ? -1 : rc[0]) + ")");
}

}  // namespace ipas::cli
