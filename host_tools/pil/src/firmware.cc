#include "safepilco/blob_layout.h"
#include "safepilco/envs/input_file.h"
#include "safepilco/pil/pil.h"

#ifndef SAFEPILCO_PIL_FIRMWARE_DIR
#error "SAFEPILCO_PIL_FIRMWARE_DIR must be defined by host_tools/pil/CMakeLists.txt"
#endif

namespace safepilco::pil {
namespace {

struct BoardBuild {
  const char* board;
  const char* preset;  // the CMake preset that cross-builds the firmware for this board
  const char* subdir;  // "" for the preset's own board, the board's name for an extra board
  const char* description;
};
// netduinoplus2 (STM32F405, ports/stm32f4) is built by the cortex-m4f preset beside mps2-an386.
constexpr BoardBuild kBoards[] = {{"mps2-an386", "cortex-m4f", "", "Arm MPS2 AN386, Cortex-M4F"},
                                  {"mps2-an385", "cortex-m3", "", "Arm MPS2 AN385, Cortex-M3"},
                                  {"netduinoplus2", "cortex-m4f", "netduinoplus2", "STM32F405, Cortex-M4F"}};

}  // namespace

const std::vector<std::string>& supported_boards() {
  static const std::vector<std::string> boards = [] {
    std::vector<std::string> names;
    for (const BoardBuild& build : kBoards) names.emplace_back(build.board);
    return names;
  }();
  return boards;
}

std::string board_description(const std::string& board) {
  for (const BoardBuild& build : kBoards)
    if (board == build.board) return build.description;
  return {};
}

std::filesystem::path default_firmware(const std::string& board) {
  for (const BoardBuild& build : kBoards) {
    if (board == build.board) {
      return std::filesystem::path(SAFEPILCO_PIL_FIRMWARE_DIR) / build.preset / "ports" / "pil" / build.subdir /
             "safepilco-pil.elf";
    }
  }
  std::string known;
  for (const std::string& name : supported_boards()) known += (known.empty() ? "" : ", ") + name;
  throw PilError("pil: unknown board '" + board + "' (supported: " + known + ")");
}

std::vector<std::uint8_t> read_blob_file(const std::filesystem::path& path) {
  std::string bytes;
  try {
    bytes = envs::read_regular_file(path.string(), "blob", blob::kMaxTotalSize);
  } catch (const envs::InputFileError& error) {
    throw PilError(std::string("pil: ") + error.what());
  }
  if (bytes.empty()) throw PilError("pil: blob file " + path.string() + " is empty");
  return std::vector<std::uint8_t>(bytes.begin(), bytes.end());
}

}  // namespace safepilco::pil
