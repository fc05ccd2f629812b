// IPAST (chapter 5, Fig. 5.2/5.3, Appendix C) as node-level logic: a field node (truth, clock
// master, referee), sensor nodes and an actor node, each driven tick by tick with plain message
// structs by the roles of common/mission/, so the in-process engine and the distributed
// processes run the same code. Time is counted in integer ticks of dt_kf. Pure: core only; no
// DDS. This header gathers the parts:
#pragma once

#include "ipas/actor_node.h"      // the actor node
#include "ipas/field_node.h"      // the truth
#include "ipas/ipast_messages.h"  // commands, reports, plans, faults
#include "ipas/ipast_options.h"   // options and ticks
#include "ipas/ipast_result.h"    // the mission's result, the referee
#include "ipas/sensor_node.h"     // a sensor
