// Returns EXIT_STATUS from main: QEMU must exit with exactly that status.
#include "safepilco/board.h"

int main() {
  safepilco::board::console_puts("returning EXIT_STATUS from main\n");
  return EXIT_STATUS;
}
