#include "runtime/faults.h"

#include <signal.h>
#include <spawn.h>
#include <unistd.h>

#include <string>
#include <vector>

#include <spdlog/spdlog.h>

extern char** environ;

namespace ipas::runtime {

void StrikeProcess(int tick, const SensorFault& f) {
  spdlog::warn("fault injected at tick {}: {}{}", tick, f.kind,
               f.kind == "stop" ? " for " + std::to_string(f.seconds) + " s" : "");
  spdlog::default_logger()->flush();
  if (f.kind == "kill") raise(SIGKILL);
  // The shell first waits (at most ~10 s) until this process is really stopped: a SIGCONT that
  // came before the SIGSTOP (this process descheduled for longer than `seconds` between the
  // spawn and raise, under load) would leave it stopped for good.
  const std::string p = std::to_string(getpid());
  const std::string cmd =
      "i=0; while [ $i -lt 1000 ] && ! grep -q '^State:[[:space:]]*T' /proc/" + p +
      "/status 2>/dev/null; do sleep 0.01; i=$((i+1)); done; sleep " + std::to_string(f.seconds) +
      "; kill -CONT " + p;
  pid_t pid = -1;
  char sh[] = "/bin/sh", c[] = "-c";
  std::vector<char> cmdv(cmd.begin(), cmd.end());
  cmdv.push_back('\0');
  char* argv[] = {sh, c, cmdv.data(), nullptr};
  if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, argv, environ) == 0) raise(SIGSTOP);
  spdlog::warn("continued after the stop");
}

}  // namespace ipas::runtime
