// The command line shared by the testbed processes: --config FILE
// [--duration S] [--append-logs] [--help] (--append-logs: a restarted life,
// common/util/log_file.h). Returns an exit code when main should stop there
// (0 after --help, 2 after a bad argument or config, with the reason and the
// usage on stderr), nullopt when it should go on with *config loaded.
#pragma once

#include <iostream>
#include <optional>
#include <string>

#include "common/config/testbed_config.h"
#include "common/util/cli.h"
#include "common/util/log_file.h"

namespace drhc {

struct TestbedArgs {
  std::string config_path;
  double duration_s = 0.0;  // 0: until SIGINT/SIGTERM
  TestbedConfig config;
};

inline std::optional<int> ParseTestbedArgs(int argc, char** argv, const std::string& name,
                                           TestbedArgs* out) {
  const std::string usage = "usage: " + name + " --config FILE [--duration S] [--append-logs]\n";
  try {
    cli::Args a(argc, argv);
    while (a.Next()) {
      const std::string f = a.flag();
      if (f == "--help" || f == "-h") {
        std::cout << usage;
        return 0;
      } else if (f == "--config") {
        out->config_path = a.Value();
      } else if (f == "--duration") {
        out->duration_s = cli::Positive(f, a.Value());
      } else if (f == "--append-logs") {
        AppendLogs() = true;
      } else {
        throw std::invalid_argument("unknown argument '" + f + "'");
      }
    }
    if (out->config_path.empty()) throw std::invalid_argument("--config is required");
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n" << usage;
    return 2;
  }
  try {
    out->config = LoadTestbedConfig(out->config_path);
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  }
  return std::nullopt;
}

}  // namespace drhc
