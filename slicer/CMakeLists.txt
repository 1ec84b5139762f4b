# cloudrp_slicer: clouds in, the layer stack out, and everything in between.
# Stands alone: no dependency on machine/, drivers/, config/ or sim/.
cloudrp_room_library(cloudrp_slicer ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC cloudrp_core Eigen3::Eigen nanoflann::nanoflann fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb Threads::Threads PkgConfig::POLYCLIPPING)
