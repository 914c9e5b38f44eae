add_library(common
  models/angle.cc
  models/motor.cc
  models/fan_map.cc
  models/hovercraft.cc
  models/nominal_params.cc
  models/wheeled.cc
  spline/cubic_spline.cc
  clock/clock_estimator.cc
  config/scenario.cc
  config/testbed_parts.cc
  config/testbed_config.cc
  config/yaml_config.cc
  cost/terms.cc
  net/peer_stats.cc
  net/udp_endpoint.cc
  rhc/controller.cc
  rhc/cost_set.cc
  rhc/flat_wheeled.cc
  rhc/plan.cc
  rhc/problem.cc
  rhc/reference.cc
  solver/ipopt_solver.cc
  sim/cases.cc
  sysid/identify.cc
  sim/lockstep_fleet.cc
  sim/metrics.cc
  sim/plant.cc
  sim/radio.cc
  sim/vision.cc
  wire/codec.cc
)
find_package(Threads REQUIRED)
target_link_libraries(common PUBLIC Eigen3::Eigen Threads::Threads yaml-cpp PRIVATE OpenSSL::Crypto)
# Ipopt is private: only solver/ipopt_solver.cc includes it. Debian's 3.11
# headers need HAVE_CSTDDEF to find <cstddef>.
target_link_libraries(common PRIVATE PkgConfig::IPOPT)
set_source_files_properties(solver/ipopt_solver.cc PROPERTIES COMPILE_DEFINITIONS HAVE_CSTDDEF)
