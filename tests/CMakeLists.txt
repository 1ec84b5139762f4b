# GoogleTest suites, one executable per test file: tests/ROOM/.../NAME_test.cpp ->
# cloudrp_test_NAME (NAME unique across the tree; a second one stops the configure).
# Test files mirror the source they test, folder for folder (slicer/cloud/read_ply.cpp ->
# tests/slicer/cloud/read_ply_test.cpp, drivers/protocol/machine_uri.cpp ->
# tests/drivers/protocol/machine_uri_test.cpp); a test of several units sits with its main
# subject (slicer/slicing/slice_cloud.h -> tests/slicer/slicing/slice_cloud_test.cpp).
# Helpers used by one room's tests sit beside them; those of several rooms in
# tests/support/ (sim_harness.h, temp_dir.h, ...). Integration tests (tests/app,
# tests/sim, tests/machine, tests/drivers, tests/console) run the real `cloudrp`
# executable and the real simulator over loopback and pseudo-terminals; they find them
# through the definitions below.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB CLOUDRP_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)

# One executable per test file (cloudrp_test_NAME), so a broken file breaks only itself.
function(cloudrp_test_suite room)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/*_test.cpp)
  foreach(src ${srcs})
    get_filename_component(name ${src} NAME_WE)
    string(REGEX REPLACE "_test$" "" name ${name})
    set(exe cloudrp_test_${name})
    if(TARGET ${exe})
      message(FATAL_ERROR "${src}: a second test file named ${name}_test.cpp (executables are "
                          "named cloudrp_test_NAME, so NAME must be unique across tests/)")
    endif()
    add_executable(${exe} ${src} ${CLOUDRP_TEST_SUPPORT})
    target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${exe} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock
      Threads::Threads)
    target_compile_definitions(${exe} PRIVATE
      CLOUDRP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      CLOUDRP_BINARY_DIR="${PROJECT_BINARY_DIR}"
      CLOUDRP_EXE="${PROJECT_BINARY_DIR}/cloudrp"
      CLOUDRP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
    if(room STREQUAL "app" OR room STREQUAL "sim" OR room STREQUAL "machine" OR room STREQUAL "drivers" OR
       room STREQUAL "console")
      add_dependencies(${exe} cloudrp)
    endif()
    cloudrp_warnings(${exe})
    if(CLOUDRP_SANITIZE)
      # The code under test keeps its -O1; the test file itself compiles at -O0 (see
      # scripts/test.sh: optimising gtest's macros costs more than it saves here).
      target_compile_options(${exe} PRIVATE -O0)
    endif()
    gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${room})
  endforeach()
endfunction()

cloudrp_test_suite(core cloudrp_core)
cloudrp_test_suite(slicer cloudrp_slicer TBB::tbb)
cloudrp_test_suite(config cloudrp_config)
cloudrp_test_suite(drivers cloudrp_drivers cloudrp_sim cloudrp_config cloudrp_machine)
cloudrp_test_suite(sim cloudrp_sim cloudrp_drivers cloudrp_config cloudrp_machine
  nlohmann_json::nlohmann_json)
cloudrp_test_suite(machine cloudrp_machine cloudrp_sim cloudrp_drivers cloudrp_config cloudrp_slicer)
cloudrp_test_suite(app cloudrp_slicer cloudrp_machine nlohmann_json::nlohmann_json)
cloudrp_test_suite(console cloudrp_console cloudrp_machine cloudrp_slicer nlohmann_json::nlohmann_json)

# The console in a real browser (tests/console/browser_test.py): Debian's chromium and
# chromium-driver through python3-selenium, the system's python3 (where Debian puts
# selenium). Exit 77 (skipped) when they are not installed.
find_program(CLOUDRP_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT CLOUDRP_SYSTEM_PYTHON3)
  find_program(CLOUDRP_SYSTEM_PYTHON3 python3)
endif()
add_test(NAME console_browser
  COMMAND ${CLOUDRP_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/console/browser_test.py
          ${PROJECT_BINARY_DIR}/cloudrp ${PROJECT_SOURCE_DIR})
set_tests_properties(console_browser PROPERTIES LABELS "browser;console" SKIP_RETURN_CODE 77 TIMEOUT 600)

# The rooms' layering (docs/conventions.md), read from their #include lines: fails naming
# the file, line and include that breaks it.
add_test(NAME layering
  COMMAND ${CLOUDRP_SYSTEM_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check_layering.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layering PROPERTIES LABELS "layering" TIMEOUT 60)
