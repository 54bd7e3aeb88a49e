#!/usr/bin/env python3
"""PIL firmware smoke test on one emulated board, without the host tools (cross presets have
none): boots the firmware under QEMU with its UART on one end of a socket pair, and speaks the
link protocol (lib/include/safepilco/pil_protocol.h, docs/pil.md) directly. The full PIL tests
(tests/pil, host preset) drive the same images through safepilco::pil.

  pil_smoke.py --emulator 'qemu|-M|board|...|-kernel' --board NAME --firmware ELF --demo ELF

Checks: hello names the board and protocol version 2; the plain image runs the fallback and the
demo image its built-in blob; a frame with a bad CRC is answered with bad_crc; the demo image,
configured for its 2-state/1-action plant, runs the policy in a step (reason 0, finite action
inside the bounds, an instruction count); shutdown ends QEMU with status 0. Exit 0 when all hold."""
import argparse
import math
import socket
import struct
import subprocess
import sys
import zlib

HELLO, CONFIGURE, STEP, SHUTDOWN, ERROR = 0x01, 0x02, 0x03, 0x08, 0xFF


def frame(kind, seq, payload=b""):
    body = bytes([kind, seq]) + struct.pack("<H", len(payload)) + payload
    return b"SP" + body + struct.pack("<I", zlib.crc32(body))


class Link:
    def __init__(self, emulator, firmware):
        self.host, device = socket.socketpair()
        self.host.settimeout(20)
        argv = list(emulator)
        # The test emulator's `-serial none` becomes the socket chardev on the inherited descriptor.
        i = argv.index("-serial")
        argv[i:i + 2] = ["-chardev", f"socket,id=link,fd={device.fileno()}", "-serial", "chardev:link"]
        self.qemu = subprocess.Popen(argv + [firmware], pass_fds=(device.fileno(),),
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        device.close()
        self.seq = 0

    def read_exact(self, n):
        data = b""
        while len(data) < n:
            chunk = self.host.recv(n - len(data))
            if not chunk:
                raise RuntimeError("link closed")
            data += chunk
        return data

    def boot_hello(self):
        """Hello, repeated every 0.25 s for up to 10 s: QEMU's STM32 USART drops bytes that arrive
        before the firmware enables it, and QEMU starts listening before the firmware runs."""
        for _ in range(40):
            self.host.settimeout(0.25)
            try:
                reply = self.request(HELLO)
            except socket.timeout:
                continue
            finally:
                self.host.settimeout(20)
            # Skip late replies to earlier hellos.
            while reply[1] != self.seq:
                reply = self.receive()
            return reply
        raise RuntimeError("no reply to hello at boot")

    def request(self, kind, payload=b"", raw=None):
        self.seq = (self.seq + 1) & 0xFF
        self.host.sendall(raw if raw is not None else frame(kind, self.seq, payload))
        return self.receive()

    def receive(self):
        header = self.read_exact(6)
        if header[:2] != b"SP":
            raise RuntimeError(f"bad sync {header[:2]!r}")
        length = struct.unpack("<H", header[4:6])[0]
        rest = self.read_exact(length + 4)
        body, crc = header[2:] + rest[:length], struct.unpack("<I", rest[length:])[0]
        if zlib.crc32(body) != crc:
            raise RuntimeError("reply CRC mismatch")
        return header[2], header[3], rest[:length]

    def close(self):
        """Never leave QEMU running: a failed check or an exception ends the emulator too."""
        if self.qemu.poll() is None:
            self.qemu.kill()
            self.qemu.wait()
        self.host.close()

    def finish(self):
        try:
            status = self.qemu.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.qemu.kill()
            status = "killed"
        log = self.qemu.stdout.read().decode(errors="replace")
        return status, log


failures = 0


def check(ok, what):
    global failures
    print(("PASS " if ok else "FAIL ") + what)
    failures += 0 if ok else 1


def hello_fields(payload):
    version = struct.unpack("<H", payload[0:2])[0]
    board = payload[2:18].split(b"\0")[0].decode()
    source = payload[29]
    return version, board, source


def run(emulator, board, firmware, demo):
    links = []
    try:
        run_links(emulator, board, firmware, demo, links)
    finally:
        for link in links:
            link.close()


def run_links(emulator, board, firmware, demo, links):
    link = Link(emulator, firmware)
    links.append(link)
    kind, _, payload = link.boot_hello()
    version, name, source = hello_fields(payload)
    check(kind == HELLO | 0x80 and version == 2 and name == board,
          f"plain image: hello from '{name}', protocol {version}")
    check(source == 0, f"plain image: fallback at boot (policy source {source})")
    bad = bytearray(frame(HELLO, 7))
    bad[-1] ^= 0xFF
    kind, _, payload = link.request(0, raw=bytes(bad))
    check(kind == ERROR and payload[0] == 1, "bad CRC answered with bad_crc")
    kind, _, _ = link.request(SHUTDOWN)
    status, log = link.finish()
    check(kind == SHUTDOWN | 0x80 and status == 0, f"plain image: shutdown, QEMU exit {status}")
    if status != 0:
        print(log)

    link = Link(emulator, demo)
    links.append(link)
    kind, _, payload = link.boot_hello()
    version, name, source = hello_fields(payload)
    check(kind == HELLO | 0x80 and name == board and source == 1,
          f"demo image: built-in blob active at boot (policy source {source})")
    d, u = 2, 1
    config = struct.pack("<BBBB", d, u, 0, 0) + struct.pack("<ff", -10.0, 10.0) + struct.pack("<f", 0.0)
    config += struct.pack(f"<{u * d}f", *([0.0] * (u * d))) + struct.pack(f"<{d}f", *([0.0] * d))
    kind, _, payload = link.request(CONFIGURE, config)
    check(kind == CONFIGURE | 0x80 and hello_fields(payload)[2] == 1,
          "demo image: configured 2x1, built-in blob re-installed")
    kind, _, payload = link.request(STEP, struct.pack("<ff", -0.5, 0.0))
    reason, _, _, nu, instructions, _ = struct.unpack("<BBBBII", payload[:12])
    action = struct.unpack("<f", payload[16:20])[0] if len(payload) >= 20 else float("nan")
    check(kind == STEP | 0x80 and reason == 0 and nu == 1 and math.isfinite(action) and -10 <= action <= 10
          and instructions > 0, f"demo image: step ran the policy (u = {action:.6f}, {instructions} instructions)")
    kind, _, _ = link.request(SHUTDOWN)
    status, log = link.finish()
    check(kind == SHUTDOWN | 0x80 and status == 0, f"demo image: shutdown, QEMU exit {status}")
    if status != 0:
        print(log)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--emulator", required=True, help="the QEMU command, arguments joined by |")
    parser.add_argument("--board", required=True)
    parser.add_argument("--firmware", required=True)
    parser.add_argument("--demo", required=True)
    args = parser.parse_args()
    try:
        run(args.emulator.split("|"), args.board, args.firmware, args.demo)
    except (RuntimeError, OSError, struct.error, IndexError) as error:
        check(False, f"link: {error}")
    print(f"{failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
