// Inside the scenario loader (not a public header): one reader and one writer per YAML section,
// each in the file of its subject, and the names and words they share with the checks.
//
// A section's reader refuses what is wrong as YAML (a wrong type, an unknown key, a key given
// where it is not allowed) and leaves ranges and consistency to CheckScenario (scenario_check.h),
// which it calls once it holds every key a check needs (RequireValidSoFar). Every key not yet
// read still holds its default, which passes, so the first problem found is one of the keys just
// read; and no reader ever reads against an earlier key that has a problem.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "config/scenario.h"
#include "config/yaml_reader.h"

namespace ipas::config {

// CheckScenario without CheckSizes: what a reader checks as it goes, while the keys not yet read
// hold their defaults (which fit each other, but not every size read so far: a grid of 5 x 5
// and the default N_P of 36). The sizes are checked once every key is read.
util::OptionProblems CheckScenarioKeys(const Scenario& s);
// Throws ConfigError("path: message") with the first problem of CheckScenarioKeys(s).
void RequireValidSoFar(const Scenario& s);

// scenario_problem.cc: name, kind, seed, workspace, grid, field, sensors, truth, start, goal.
void ParseProblem(Section& root, Scenario& s);
void EmitProblem(YAML::Emitter& e, const Scenario& s);

// scenario_estimation.cc: estimation (both kinds) and ipas (kind: ipas).
void ParseEstimation(Section& root, Scenario& s);
void EmitEstimation(YAML::Emitter& e, const Scenario& s);
void ParseStatic(Section& root, Scenario& s);
void EmitStatic(YAML::Emitter& e, const Scenario& s);

// scenario_time_varying.cc (kind: ipast): dynamics, time, ipast.
void ParseTimeVarying(Section& root, Scenario& s);
void EmitTimeVarying(YAML::Emitter& e, const Scenario& s);

// scenario_deployment.cc: deployment and security (where the processes run and how they
// authenticate). The deployment's hosts are read from the raw node (host names are its keys).
void ParseDeployment(const YAML::Node& root_node, Section& root, Scenario& s);
void EmitDeployment(YAML::Emitter& e, const Deployment& d);
void ParseSecurity(Section& root, Scenario& s);
void EmitSecurity(YAML::Emitter& e, const Security& sec);

// scenario_faults.cc (kind: ipast): faults.
void ParseFaults(Section& root, Scenario& s);
void EmitFaults(YAML::Emitter& e, const Faults& f);

// ---- names and words shared by the readers, the writers and the checks ---------------------
const char* WidthName(field::WidthFormula w);      // released | text
const char* UpdateName(estimation::UpdateForm u);  // information | tmatrix
const char* InitialName(InitialPlacement p);       // start | spread | random

// "field_sim", "actor", "sensor K": a process's name in a deployment.
std::string ProcessName(const std::string& kind, int id = -1);
// The refusals of a deployment that the loader (at the place in the YAML) and CheckDeployment
// (in the struct) share; `got` as the message shows it ("'sensor 5'", "a list").
std::string NotAProcess(int n_s, const std::string& got);                        // a process entry
std::string AlreadyOnHost(const std::string& process, const std::string& host);  // listed twice
std::string BadHostName(const std::string& got);                                 // a host's name

}  // namespace ipas::config
