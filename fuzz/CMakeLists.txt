# libFuzzer targets, one per parser: fuzz/fuzz_NAME.cpp, seeds in fuzz/corpus/NAME/.
# Configure with CC=clang CXX=clang++ -DCLOUDRP_FUZZ=ON (the top-level CMakeLists then
# builds every library with -fsanitize=fuzzer-no-link,address,undefined); run them with
# scripts/fuzz.sh. Every target links the parser rooms (slicer, config, drivers and the
# protocol definitions); a target that needs more lists it in CLOUDRP_FUZZ_EXTRA_LIBS_<target>.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CLOUDRP_FUZZ needs clang (libFuzzer)")
endif()
# The machine-side targets: the sim's Modbus handler, command state machine and store
# (the sim's rooms only, CLOUDRP_FUZZ_LIBS_<target> replacing the parser rooms), and the
# controller's send journal.
set(CLOUDRP_FUZZ_SIM_LIBS cloudrp_sim cloudrp_protocol cloudrp_config nlohmann_json::nlohmann_json)
set(CLOUDRP_FUZZ_LIBS_fuzz_modbus_pdu ${CLOUDRP_FUZZ_SIM_LIBS})
set(CLOUDRP_FUZZ_LIBS_fuzz_sim_commands ${CLOUDRP_FUZZ_SIM_LIBS})
set(CLOUDRP_FUZZ_LIBS_fuzz_sim_journal ${CLOUDRP_FUZZ_SIM_LIBS})
# The send journal alone (not the whole machine room, which needs the whole slicer).
set(CLOUDRP_FUZZ_LIBS_fuzz_send_journal cloudrp_protocol cloudrp_config nlohmann_json::nlohmann_json)
set(CLOUDRP_FUZZ_SOURCES_fuzz_send_journal ${PROJECT_SOURCE_DIR}/machine/journal.cpp
    ${PROJECT_SOURCE_DIR}/machine/job_id.cpp ${PROJECT_SOURCE_DIR}/core/format_error.cpp)
file(GLOB CLOUDRP_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${CLOUDRP_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} ${CLOUDRP_FUZZ_SOURCES_${name}})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  if(DEFINED CLOUDRP_FUZZ_LIBS_${name})
    target_link_libraries(${name} PRIVATE ${CLOUDRP_FUZZ_LIBS_${name}})
  else()
    target_link_libraries(${name} PRIVATE cloudrp_slicer cloudrp_config cloudrp_drivers
      cloudrp_protocol ${CLOUDRP_FUZZ_EXTRA_LIBS_${name}})
  endif()
  cloudrp_warnings(${name})
endforeach()
