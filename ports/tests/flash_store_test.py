#!/usr/bin/env python3
"""board.netduinoplus2.flash_store_preloaded: runs the writer build of flash_store_test under
QEMU, turns its SLOT line into slot_a.bin, and runs the preloaded build with the image loaded
into flash sector 1 (-device loader). Exit status: the preloaded build's (0: slot A booted)."""
import argparse
import subprocess
import sys

parser = argparse.ArgumentParser()
parser.add_argument("--emulator", required=True, help="QEMU command, arguments joined by |, -kernel last")
parser.add_argument("--writer", required=True)
parser.add_argument("--preloaded", required=True)
parser.add_argument("--image", required=True)
args = parser.parse_args()
emulator = args.emulator.split("|")
done = subprocess.run(emulator + [args.writer], capture_output=True, text=True, timeout=60)
print(done.stdout, end="")
lines = [l for l in done.stdout.splitlines() if l.startswith("SLOT ")]
if done.returncode != 0 or len(lines) != 1:
    sys.exit(f"writer failed (exit {done.returncode})")
with open(args.image, "wb") as f:
    f.write(bytes.fromhex(lines[0][5:]))
loader = ["-device", f"loader,file={args.image},addr=0x08004000"]
done = subprocess.run(emulator[:-1] + loader + [emulator[-1], args.preloaded], capture_output=True, text=True, timeout=60)
print(done.stdout, done.stderr, end="")
sys.exit(done.returncode)
