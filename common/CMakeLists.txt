add_library(common
  app/closed_loop_cost.cc
  app/core_summaries.cc
  app/lockstep_fleet.cc
  app/process_driver.cc
  app/summary.cc
  clock/clock_estimator.cc
  clock/global_time.cc
  config/scenario.cc
  config/scenario_facts.cc
  config/scenario_yaml.cc
  config/testbed_config.cc
  config/yaml_config.cc
  cost/path_around.cc
  cost/terms.cc
  link/envelope.cc
  link/link_faults.cc
  models/actuators.cc
  models/angle.cc
  models/fan_map.cc
  models/hovercraft.cc
  models/kind.cc
  models/motor.cc
  models/nominal_params.cc
  models/wheeled.cc
  net/peer_stats.cc
  net/udp_endpoint.cc
  node/node_config.cc
  rhc/controller.cc
  rhc/cost_set.cc
  rhc/flat_wheeled.cc
  rhc/plan.cc
  rhc/presets.cc
  rhc/joint_problem.cc
  rhc/problem.cc
  rhc/reference.cc
  sim/plant.cc
  sim/radio.cc
  sim/vision.cc
  solver/dense_lm.cc
  solver/ipopt_dense_linear_solver.cc
  solver/ipopt_solver.cc
  spline/cubic_spline.cc
  sysid/identify.cc
  testbed/plant_core.cc
  testbed/radio_core.cc
  testbed/testbed_parts.cc
  testbed/vision_core.cc
  view/fleet_view.cc
  view/run_log.cc
  view/scene.cc
  view/viewer_app.cc
  wire/codec.cc
)
find_package(Threads REQUIRED)
target_link_libraries(common PUBLIC Eigen3::Eigen Threads::Threads yaml-cpp nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto)
# Ipopt is private: only the two solver/ipopt_*.cc files include it. Debian's
# 3.11 headers need HAVE_CSTDDEF to find <cstddef>; the algorithm-builder and
# linear-solver headers Debian does not ship are vendored, unchanged, from the
# 3.11.9 release that Debian packages (third_party/ipopt-3.11.9).
target_link_libraries(common PRIVATE PkgConfig::IPOPT)
set_source_files_properties(solver/ipopt_solver.cc solver/ipopt_dense_linear_solver.cc PROPERTIES
  COMPILE_DEFINITIONS HAVE_CSTDDEF
  COMPILE_OPTIONS "-isystem;${PROJECT_SOURCE_DIR}/third_party/ipopt-3.11.9/include")
