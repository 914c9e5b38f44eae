add_executable(wire_corpus make_corpus.cc)
target_link_libraries(wire_corpus PRIVATE common)

# The fuzzer needs a compiler with libFuzzer (clang): configure a separate
# build with -DCMAKE_CXX_COMPILER=clang++ -DDRHC_FUZZ=ON.
option(DRHC_FUZZ "Build the libFuzzer target for wire Decode" OFF)
if(DRHC_FUZZ)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
  check_cxx_source_compiles(
    "#include <cstdint>\n#include <cstddef>\nextern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }"
    DRHC_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  if(DRHC_HAVE_LIBFUZZER)
    add_executable(wire_decode_fuzzer wire_decode_fuzzer.cc)
    target_compile_options(wire_decode_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(wire_decode_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(wire_decode_fuzzer PRIVATE common)
    target_compile_definitions(wire_decode_fuzzer PRIVATE
      DRHC_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scripts/scenarios")
  else()
    message(WARNING "DRHC_FUZZ=ON but the compiler has no libFuzzer; the fuzzer is not built")
  endif()
endif()
