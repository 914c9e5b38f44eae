// The machine-readable summary every process writes into the run folder at
// its end (NAME.summary.json: node_3.summary.json, plant_sim.summary.json,
// clock_master.summary.json, ...), the same from a process run and from
// lockstep; scripts/runreport.py reads these, never a process's printed
// text. Every key names its unit; percentiles are common/util/percentile.h's
// (a node's run-long series past 4096 values: common/util/quantile_sketch.h's,
// within 0.5 %).
// What each core reports is in common/app/core_summaries.h.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "common/wire/codec.h"

namespace drhc {

// LOG with a suffix before its extension: node_1.csv → node_1_rx.csv.
std::string SiblingLog(std::string path, const std::string& suffix);
// Where process NAME's summary goes: beside its log (NAME.summary.json).
std::filesystem::path SummaryPath(const std::string& log, const std::string& name);

// The datagrams a process accepted and rejected, by reason.
nlohmann::json DatagramsJson(const wire::DecodeStats& d);

// Writes j to path (pretty-printed); throws std::runtime_error naming the
// path when it cannot.
void WriteSummary(const std::filesystem::path& path, const nlohmann::json& j);

}  // namespace drhc
