# cloudrp_protocol: the register map, job-protocol definitions and machine URIs shared
# with sim/ (and config/, whose profiles carry a URI).
# cloudrp_drivers: the Link interface and its backends (Modbus TCP/RTU, serial line, the
# serial port itself), and MachineClient. Depends on the protocol only
# (docs/conventions.md): a slicer layer becomes a payload in machine/make_payload.
cloudrp_room_library(cloudrp_protocol ${CMAKE_CURRENT_SOURCE_DIR}/protocol PUBLIC cloudrp_core fmt::fmt)
cloudrp_room_library(cloudrp_drivers ${CMAKE_CURRENT_SOURCE_DIR}
  EXCLUDE "/drivers/protocol/"
  PUBLIC cloudrp_protocol fmt::fmt
  PRIVATE PkgConfig::MODBUS PkgConfig::SERIALPORT Threads::Threads)
