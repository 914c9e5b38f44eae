# Ceres's Levenberg-Marquardt, the comparison for the dense backend: only the
# benchmark and the frozen-problem test link it (common/solver/solver.h's
# BoxBackend says why).
find_package(Ceres REQUIRED)
add_library(ceres_lm STATIC ceres_lm.cc)
target_link_libraries(ceres_lm PUBLIC common PRIVATE Ceres::ceres)

add_executable(solver_bench solver_bench.cc)
target_link_libraries(solver_bench PRIVATE harness ceres_lm benchmark::benchmark)

# The wire's cost per datagram (encode, decode, the tag).
add_executable(wire_bench wire_bench.cc)
target_link_libraries(wire_bench PRIVATE common benchmark::benchmark OpenSSL::Crypto)
