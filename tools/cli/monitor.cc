#include "monitor.h"

#include <chrono>
#include <cstdio>
#include <string>

#include "transport/participant.h"
#include "transport/reader.h"
#include "transport/shutdown.h"

namespace ipas::cli {

int RunMonitor(int domain, const std::string& mission, double idle_s, int every,
               const std::string& security_dir, const std::string& discovery_server) {
  namespace tr = ipas::transport;
  using Clock = std::chrono::steady_clock;
  tr::InstallShutdownHandlers();
  tr::ParticipantOptions po;
  po.domain_id = domain;
  po.mission = mission;
  po.on_other_mission = [](const std::string& other) {
    std::printf("mission %s has participants on the domain\n", other.c_str());
    std::fflush(stdout);
  };
  if (!security_dir.empty()) po.security = tr::SecurityFilesFor(security_dir, "monitor");
  if (!discovery_server.empty() && !tr::ParseDiscoveryServer(discovery_server, &po)) {
    std::fprintf(stderr, "ipas: error: --discovery-server: must be ADDR:PORT or ADDR:PORT,ADDR:PORT "
                 "(IPv4 addresses, ports 1-65535), got '%s'\n", discovery_server.c_str());
    return 2;
  }
  tr::Participant part(po);
  tr::Reader<msg::ActorTickDone> done_r(part, tr::kActorTickDoneTopic, tr::kStreamReaderProfile);
  tr::Reader<msg::Plan> plan_r(part, tr::kPlanTopic, tr::kStreamReaderProfile);
  tr::Reader<msg::ClockTick> clock_r(part, tr::kClockTickTopic, tr::kStreamReaderProfile);
  std::printf("ipas monitor: domain %d, %s (read-only), waiting for a mission...\n", domain,
              mission == tr::kAnyMission ? "every mission" : ("mission " + mission).c_str());
  std::fflush(stdout);
  auto last = Clock::now();
  long commands = 0;
  while (!tr::ShutdownRequested()) {
    bool any = false;
    while (auto p = plan_r.Take(std::chrono::milliseconds(0))) {
      any = true;
      std::printf("plan %d (l=%d) ready at tick %d: %zu vertices, J_hat=%.3f, Var=%.4g, "
                  "eps1=%.4g%s\n",
                  p->index(), p->l(), p->ready_tick(), p->vertices().size(), p->estimated_cost(),
                  p->variance(), p->eps1(), p->accepted() ? "  accepted" : "");
    }
    while (auto d = done_r.Take(std::chrono::milliseconds(0))) {
      any = true;
      commands += static_cast<long>(d->commands().size());
      if (every > 0 && d->tick() % every == 0)
        std::printf("tick %d: %d plans so far, %ld sensor commands\n", d->tick(), d->n_plans(),
                    commands);
      if (d->done()) std::printf("actor done at tick %d\n", d->tick());
    }
    if (auto c = clock_r.Take(std::chrono::milliseconds(20))) {
      any = true;
      if (c->stop()) {
        std::printf("mission stopped at tick %d (t = %.2f s)\n", c->tick(), c->time_s());
        return 0;
      }
    }
    std::fflush(stdout);
    if (any) {
      last = Clock::now();
    } else if (std::chrono::duration<double>(Clock::now() - last).count() > idle_s) {
      std::printf("no traffic for %.0f s\n", idle_s);
      return 1;
    }
  }
  return 0;
}

}  // namespace ipas::cli
