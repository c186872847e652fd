// What run.json records about how and where a run was made (beside build_info.h): the command
// line and its --set values, the thread count asked for and the one OpenMP resolved, the host's
// CPU and the start time; and probes.json, the sidecar that gives each probes.csv column's unit
// and meaning.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace slosh::app {

// {"command_line", "sets", "threads_requested" (0: the default), "threads" (resolved),
//  "host_cpu", "cpus", "start_time" (UTC, ISO 8601)}
nlohmann::json run_invocation(const std::vector<std::string>& command_line,
                              const std::vector<std::string>& sets, int threads_requested);

// The probes.json document for a probes.csv with these columns (probes_header).
nlohmann::json probe_columns_doc(bool front);

}  // namespace slosh::app
