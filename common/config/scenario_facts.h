// The facts of a loaded scenario that the launcher (scripts/experiment) and
// the report (scripts/runreport.py) need, with every default filled in by
// the loader, so that neither re-reads the scenario's schema: durations,
// seeds, each process's address and log, each vehicle's model, role,
// neighbours (r_ij) and node address, the obstacles. `node --print-facts`
// prints it; the launcher writes it into the run folder as facts.yaml.
#pragma once

#include <string>

#include "common/config/scenario.h"

namespace drhc {

std::string ScenarioFactsYaml(const Scenario& sc);

}  // namespace drhc
