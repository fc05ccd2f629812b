// What every role of one mission is built from, for either kind: IPAST (ticks of dt_kf) or
// static IPAS (one tick per iteration). Every engine and every process builds the same setup
// from the same scenario. Pure: core only; no DDS.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "field/dynamics.h"
#include "ipas/ipas.h"
#include "ipas/ipast.h"
#include "ipas/problem.h"

namespace ipas::mission {

struct MissionSetup {
  bool is_static = false;
  std::string name;                  // the scenario's (journal header)
  const StaticProblem* problem = nullptr;
  std::shared_ptr<const StaticProblem> owned_problem;  // when the setup owns it
  field::DiscreteDynamics dynamics;  // IPAST
  Eigen::VectorXd theta0;            // the truth (static: theta; IPAST: Theta_0)
  std::uint64_t seed = 1;
  IpasOptions ipas;                  // static
  IpastOptions ipast;                // IPAST
  // faults: whether the scenario has a faults section (then a sensor without a report within
  // report_timeout is lost; without one a missing report ends the mission), what it injects,
  // and how many times the actor is restarted.
  bool faults_present = false;
  double report_timeout_s = 1.0;
  int actor_restarts = 0;
  int sensor_restarts = 0;  // per sensor: a missing report waits for the restarted sensor
  std::vector<SensorFault> faults;
  // Derived (Finish()): sensors, last tick, IPAST's s_0 and the bases the sensors serve.
  int n_s = 0;
  int final_tick = 0;
  std::vector<int> s0, b0;

  // Fills the derived fields; call after setting the others.
  void Finish();
  // Every sensor node as tick 0 finds it.
  std::vector<SensorNode> Sensors() const;
  // The estimation network is on (IPAST with estimation.mode icf | kcf | local).
  bool networked() const;
  IpastSetup ipast_setup() const;
};

MissionSetup IpastMission(const IpastSetup& setup, const IpastOptions& options);
MissionSetup StaticMission(const StaticProblem& problem, const IpasOptions& options,
                           const Eigen::VectorXd& theta, std::uint64_t seed);

}  // namespace ipas::mission
