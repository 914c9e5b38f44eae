cmake_minimum_required(VERSION 3.25)
project(drhc_fleet LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(DRHC_WERROR "Treat compiler warnings as errors" OFF)
add_compile_options(-Wall -Wextra)
if(DRHC_WERROR)
  add_compile_options(-Werror)
endif()
# Sanitizers for every target (scripts/sanitize): e.g. address,undefined.
# Undefined behaviour aborts instead of printing and going on.
set(DRHC_SANITIZE "" CACHE STRING "Sanitizers to build with (-fsanitize=...), empty: none")
if(DRHC_SANITIZE)
  add_compile_options(-fsanitize=${DRHC_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${DRHC_SANITIZE})
endif()

# Every executable lands in build/bin/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Repository root on the include path: #include "common/models/wheeled.h".
include_directories(${CMAKE_SOURCE_DIR})

add_subdirectory(common)
add_subdirectory(lockstep)
add_subdirectory(closed_loop_cost)
add_subdirectory(node)
add_subdirectory(clock_master)
add_subdirectory(comm_probe)
add_subdirectory(plant_sim)
add_subdirectory(vision_emulator)
add_subdirectory(radio_bridge)
add_subdirectory(sysid)
add_subdirectory(viewer)

enable_testing()
add_subdirectory(tests)
