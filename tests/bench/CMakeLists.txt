add_executable(solver_bench solver_bench.cc)
target_link_libraries(solver_bench PRIVATE harness benchmark::benchmark)
