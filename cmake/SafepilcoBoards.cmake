# The boards a cross build makes images for: the preset's board (SAFEPILCO_BOARD) first, then
# SAFEPILCO_EXTRA_BOARDS of the same CPU (ports/CMakeLists.txt registers them).
#   safepilco_preset_boards(<out>)              list of board names
#   safepilco_board_target(<board> <out>)       the board library to link
#   safepilco_board_emulator(<board> <out>)     the QEMU command (a list), -kernel last
#   safepilco_board_suffix(<board> <out>)       "" for the preset's board, "_<board>" otherwise
#   safepilco_use_board(<target> <board>)       links the board and sets the target's emulator
function(safepilco_preset_boards out)
  get_property(boards GLOBAL PROPERTY SAFEPILCO_BOARDS)
  set(${out} ${boards} PARENT_SCOPE)
endfunction()

function(safepilco_board_target board out)
  get_property(target GLOBAL PROPERTY SAFEPILCO_BOARD_TARGET_${board})
  set(${out} ${target} PARENT_SCOPE)
endfunction()

function(safepilco_board_emulator board out)
  get_property(emulator GLOBAL PROPERTY SAFEPILCO_BOARD_EMULATOR_${board})
  set(${out} ${emulator} PARENT_SCOPE)
endfunction()

function(safepilco_board_suffix board out)
  if(board STREQUAL SAFEPILCO_BOARD)
    set(${out} "" PARENT_SCOPE)
  else()
    string(REPLACE "-" "_" name ${board})
    set(${out} "_${name}" PARENT_SCOPE)
  endif()
endfunction()

function(safepilco_use_board target board)
  safepilco_board_target(${board} board_target)
  safepilco_board_emulator(${board} emulator)
  target_link_libraries(${target} PRIVATE ${board_target})
  set_target_properties(${target} PROPERTIES CROSSCOMPILING_EMULATOR "${emulator}")
endfunction()
