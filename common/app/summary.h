// The machine-readable summary every process writes into the run folder at
// its end (NAME.summary.json: node_3.summary.json, plant_sim.summary.json,
// ...), the same from a process run and from lockstep; scripts/runreport.py
// reads these, never a process's printed text. Every key names its unit;
// percentiles are common/util/percentile.h's.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "common/node/node_core.h"
#include "common/testbed/plant_core.h"
#include "common/testbed/radio_core.h"
#include "common/testbed/vision_core.h"
#include "common/wire/codec.h"

namespace drhc {

// LOG with a suffix before its extension: node_1.csv → node_1_rx.csv.
std::string SiblingLog(std::string path, const std::string& suffix);

// Where process NAME's summary goes: beside its log (NAME.summary.json).
std::filesystem::path SummaryPath(const std::string& log, const std::string& name);

// Per node: steps, misses, fallbacks, neutral steps, neighbour LOST events,
// solver iterations, solve time, measurement age and StatePlan delay
// percentiles, and its datagrams accepted and rejected by reason.
nlohmann::json NodeSummaryJson(const NodeSummary& s, const wire::DecodeStats& datagrams);
// The two lines a node prints at its end (a process to stdout, lockstep into
// node_ID.out).
std::string NodeSummaryLines(const NodeSummary& s, const wire::DecodeStats& datagrams);

nlohmann::json PlantSummaryJson(const PlantCore& plant);
nlohmann::json VisionSummaryJson(const VisionCore& vision);
nlohmann::json RadioSummaryJson(const RadioCore& radio);
// The datagrams a testbed process accepted and rejected, by reason.
nlohmann::json DatagramsJson(const wire::DecodeStats& d);

// Writes j to path (pretty-printed); throws std::runtime_error naming the
// path when it cannot.
void WriteSummary(const std::filesystem::path& path, const nlohmann::json& j);

}  // namespace drhc
