# cloudrp — direct slicing of point clouds into variable-thickness layers, and the
# machine side that builds them.  See README.md for the two commands that matter.
cmake_minimum_required(VERSION 3.22)
project(cloudrp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CLOUDRP_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(CLOUDRP_WERROR "Treat warnings as errors" OFF)
option(CLOUDRP_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(CLOUDRP_BENCH "Build Google Benchmark targets" ON)
option(CLOUDRP_TESTS "Build the test suite" ON)

include(cmake/warnings.cmake)
include(cmake/sanitizers.cmake)
include(cmake/room_library.cmake)

# Dependencies: Debian packages only (scripts/deps.sh installs them).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)
pkg_check_modules(SERIALPORT REQUIRED IMPORTED_TARGET libserialport)
pkg_check_modules(POLYCLIPPING REQUIRED IMPORTED_TARGET polyclipping)

# A fuzz build instruments every library for libFuzzer's coverage and the sanitizers;
# the fuzz targets themselves link the libFuzzer main (fuzz/CMakeLists.txt).
if(CLOUDRP_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# One library per room; dependencies run one way (docs/conventions.md; the test suite's
# `layering` check, scripts/check_layering.py, fails on an include that breaks them):
#   cloudrp (app) -> console -> machine -> drivers, config, slicer(scan vectors, file formats)
#   console -> sim (the embedded machine)
#   sim -> drivers/protocol, drivers/serial_port.h, config, slicer(planar geometry)
#   drivers -> drivers/protocol only
#   config -> drivers/protocol (machine_uri.h)
#   slicer stands alone, on core.
#   core (coordinates, the layer stack, file errors, units) under every room.
add_subdirectory(core)
add_subdirectory(slicer)
add_subdirectory(config)
add_subdirectory(drivers)
add_subdirectory(sim)
add_subdirectory(machine)
add_subdirectory(console)
add_subdirectory(app)

if(CLOUDRP_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CLOUDRP_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
if(CLOUDRP_FUZZ)
  add_subdirectory(fuzz)
endif()
