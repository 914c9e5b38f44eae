// What each core reports in its summary (common/app/summary.h): the node's
// steps, misses, fallbacks, iterations and time percentiles, the testbed
// processes' counts.
#pragma once

#include <string>

#include "common/clock/global_time.h"

#include "common/app/process_driver.h"
#include "common/app/summary.h"
#include "common/node/node_core.h"
#include "common/testbed/plant_core.h"
#include "common/testbed/radio_core.h"
#include "common/testbed/vision_core.h"

namespace drhc {

// Per node: steps, misses, fallbacks, neutral steps, neighbour LOST events,
// solver iterations, solve time, measurement age and StatePlan delay
// percentiles, and its datagrams accepted and rejected by reason.
nlohmann::json NodeSummaryJson(const NodeSummary& s, const wire::DecodeStats& datagrams);
// The two lines a node prints at its end (a process to stdout, lockstep into
// node_ID.out).
std::string NodeSummaryLines(const NodeSummary& s, const wire::DecodeStats& datagrams);

nlohmann::json PlantSummaryJson(const PlantCore& plant);
// A process's sync history (ever synced, losses, the last reason).
nlohmann::json SyncJson(const SyncHealth& h);
// What the seeded fault layer did to a sender's datagrams.
nlohmann::json LinkFaultsJson(const LinkFaultCounts& c);
// A process's driver numbers for its summary: datagrams, sync, and the
// link faults when the scenario has any.
nlohmann::json DriverJson(const ProcessDriver& d);
nlohmann::json VisionSummaryJson(const VisionCore& vision);
nlohmann::json RadioSummaryJson(const RadioCore& radio);

}  // namespace drhc
