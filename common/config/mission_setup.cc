#include "config/mission_setup.h"

#include <memory>

namespace ipas::config {

mission::MissionSetup MakeMission(const Scenario& sc) {
  mission::MissionSetup m;
  m.owned_problem = std::make_shared<const StaticProblem>(MakeProblem(sc));
  m.problem = m.owned_problem.get();
  m.is_static = sc.kind == "ipas";
  m.name = sc.name;
  m.seed = sc.seed;
  m.theta0 = TruthTheta(sc);
  m.ipas = sc.ipas;
  m.ipast = sc.ipast;
  if (!m.is_static) m.dynamics = MakeDynamics(sc, *m.problem);
  m.faults_present = sc.faults.present;
  m.report_timeout_s = sc.faults.report_timeout;
  m.actor_restarts = sc.faults.actor_restarts;
  m.sensor_restarts = sc.faults.sensor_restarts;
  m.faults = sc.faults.inject;
  m.Finish();
  return m;
}

}  // namespace ipas::config
