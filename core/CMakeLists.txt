# cloudrp_core: the floor under every room — the value types and rules three rooms
# share: fixed-point coordinates, the layer stack, file errors and atomic writes, text
# lexing, scan settings, units and the one "same height" tolerance. Standard library only.
cloudrp_room_library(cloudrp_core ${CMAKE_CURRENT_SOURCE_DIR})
