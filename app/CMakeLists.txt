# The one executable, `cloudrp`. One file per subcommand (cmd_*.cpp); each registers
# itself with the command registry, so adding a subcommand touches no shared file.
file(GLOB CLOUDRP_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(cloudrp ${CLOUDRP_APP_SOURCES})
target_include_directories(cloudrp PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cloudrp PRIVATE cloudrp_console cloudrp_machine cloudrp_sim cloudrp_slicer
  cloudrp_drivers cloudrp_config CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
  TBB::tbb Threads::Threads)
cloudrp_warnings(cloudrp)
# The executable lives at build/cloudrp (README, scripts).
set_target_properties(cloudrp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
