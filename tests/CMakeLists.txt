include(GoogleTest)

function(drhc_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE common GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

drhc_test(models_test)
drhc_test(spline_test)
drhc_test(cost_test)
drhc_test(flat_test)
drhc_test(solver_test)
drhc_test(closed_loop_test)
drhc_test(wire_test)
drhc_test(clock_test)

add_subdirectory(bench)
add_subdirectory(fuzz)
target_compile_definitions(wire_test PRIVATE
  DRHC_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
