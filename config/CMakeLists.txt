# cloudrp_config: YAML machine profiles, validated. Shipped profiles in profiles/.
# A profile's connection is a protocol::MachineUri (drivers/protocol/machine_uri.h).
cloudrp_room_library(cloudrp_config ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC cloudrp_core cloudrp_protocol fmt::fmt PRIVATE yaml-cpp)
