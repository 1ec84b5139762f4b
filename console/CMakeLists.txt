# cloudrp_console: the operator console behind `cloudrp serve` (docs/console.md): machines,
# jobs, queues, the job runner of machine/ (the code `send` runs), SQLite, the HTTP API and
# the page (console/web/, compiled in). Depends on machine (and sim for the embedded
# machine, drivers, config below it); nothing depends on it but app.
find_package(SQLite3 REQUIRED)
# cpp-httplib: Debian builds it as a library (libcpp-httplib.so, /usr/include/httplib.h
# declaring it, with TLS, zlib and brotli on: its users must compile with the same
# definitions, hence PUBLIC); pkg-config says how.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
include(${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake)
file(GLOB CLOUDRP_WEB_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
list(SORT CLOUDRP_WEB_FILES)
cloudrp_embed_files(${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp cloudrp::console web_asset ${CLOUDRP_WEB_FILES})
cloudrp_room_library(cloudrp_console ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC cloudrp_machine cloudrp_sim cloudrp_drivers cloudrp_config nlohmann_json::nlohmann_json
         PkgConfig::HTTPLIB
  PRIVATE SQLite::SQLite3 fmt::fmt Threads::Threads)
target_sources(cloudrp_console PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
