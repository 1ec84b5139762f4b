# cloudrp_sim: the simulated RP machine (same protocol as a real one). Knows nothing of
# machine/; shares the protocol definitions with drivers/; checks a laser layer's scan
# vectors with the slicer's planar geometry (region_ops, region_index); opens its end of
# a serial line with drivers/serial_port.h (the only driver it uses).
cloudrp_room_library(cloudrp_sim ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC cloudrp_protocol cloudrp_config nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE cloudrp_slicer cloudrp_drivers PkgConfig::MODBUS PkgConfig::SERIALPORT Threads::Threads)
