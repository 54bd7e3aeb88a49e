# Processor-in-the-loop host driver: safepilco::pil (docs/pil.md). It runs the PIL firmware that
# the cross presets build; SAFEPILCO_PIL_FIRMWARE_DIR is where it looks for them:
#   <dir>/cortex-m4f/ports/pil/safepilco-pil.elf   (mps2-an386)
#   <dir>/cortex-m3/ports/pil/safepilco-pil.elf    (mps2-an385)
set(SAFEPILCO_PIL_FIRMWARE_DIR "${PROJECT_SOURCE_DIR}/build" CACHE PATH
    "Build tree holding the cross presets' PIL firmware (<dir>/<preset>/ports/pil/safepilco-pil.elf)")

add_library(safepilco_pil STATIC
  src/emulated_device.cc
  src/firmware.cc
  src/link.cc
  src/qemu_process.cc
  src/run_pil.cc
  src/serial_port.cc
  src/session.cc
  src/upload.cc)
add_library(safepilco::pil ALIAS safepilco_pil)
target_include_directories(safepilco_pil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(safepilco_pil PRIVATE SAFEPILCO_PIL_FIRMWARE_DIR="${SAFEPILCO_PIL_FIRMWARE_DIR}")
target_link_libraries(safepilco_pil
  PUBLIC safepilco::pil_protocol safepilco::runtime safepilco::envs Eigen3::Eigen
  PRIVATE safepilco::warnings)
