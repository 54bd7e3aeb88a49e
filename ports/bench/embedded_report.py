#!/usr/bin/env python3
"""Writes build/<preset>/bench/embedded.json: instructions per control step for every size of
issue 2's table (from the bench firmware under QEMU -icount shift=0), the runtime's flash and
static RAM (size probe minus baseline image), and its maximum stack depth (call graph of
-fcallgraph-info=su, i.e. the -fstack-usage frame sizes summed along the deepest call path).

Run by the `bench-embedded` target (ports/bench/CMakeLists.txt), not by hand."""
import argparse
import json
import os
import re
import subprocess
import sys

TARGETS = [  # issue 2, item 9: targets on Cortex-M4F
    {"what": "Swimmer RBF step", "task": "Swimmer", "max_instructions": 4000},
    {"what": "BAS linear step", "task": "BAS", "max_instructions": 150},
]
FLASH_TARGET_BYTES = 12 * 1024
LOADED_SECTIONS = (".text", ".rodata", ".data", ".bss", ".init_array", ".ARM.exidx")


def run_bench(emulator, firmware):
    done = subprocess.run(emulator + [firmware], capture_output=True, text=True, timeout=300)
    if done.returncode != 0:
        sys.exit(f"bench firmware failed (exit {done.returncode}):\n{done.stdout}{done.stderr}")
    steps = [json.loads(line[len("BENCH "):]) for line in done.stdout.splitlines() if line.startswith("BENCH {")]
    gate = [json.loads(line[len("BENCH-GATE "):]) for line in done.stdout.splitlines()
            if line.startswith("BENCH-GATE {")]
    if not steps:
        sys.exit(f"bench firmware printed no results:\n{done.stdout}")
    return steps, gate


def sections(size_tool, elf):
    out = subprocess.run([size_tool, "-A", elf], capture_output=True, text=True, check=True).stdout
    sizes = {}
    for line in out.splitlines():
        fields = line.split()
        if len(fields) >= 2 and fields[0] in LOADED_SECTIONS:
            sizes[fields[0]] = int(fields[1])
    return sizes


def runtime_size(size_tool, probe, baseline):
    with_runtime, without = sections(size_tool, probe), sections(size_tool, baseline)
    diff = {name: with_runtime.get(name, 0) - without.get(name, 0) for name in LOADED_SECTIONS}
    flash = diff[".text"] + diff[".rodata"]
    return {
        "flash_bytes": flash,  # .text + .rodata
        "flash_with_data_init_bytes": flash + diff[".data"] + diff[".init_array"] + diff[".ARM.exidx"],
        "text_bytes": diff[".text"],
        "rodata_bytes": diff[".rodata"],
        "data_bytes": diff[".data"],
        "bss_bytes": diff[".bss"],
        "static_ram_bytes": diff[".data"] + diff[".bss"],
        "method": "size-probe image (controller: loader + policies + gate, no printf) minus baseline image",
    }


NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
FRAME = re.compile(r"(\d+) bytes \(([^)]*)\)")


def call_graph(ci_files):
    frames, labels, edges = {}, {}, {}
    for path in ci_files:
        with open(path) as handle:
            text = handle.read()
        for title, label in NODE.findall(text):
            match = FRAME.search(label)
            labels.setdefault(title, label.split("\\n")[0])
            if match:
                frames[title] = (int(match.group(1)), match.group(2))
        for source, target in EDGE.findall(text):
            edges.setdefault(source, set()).add(target)
    # GCC names local and weak definitions "<file>:<symbol>"; callers elsewhere use "<symbol>".
    for title in list(frames):
        symbol = title.rsplit(":", 1)[-1]
        if symbol != title and symbol not in frames:
            frames[symbol] = frames[title]
    return frames, labels, edges


def deepest(function, frames, edges, unknown, stack=()):
    if function in stack:
        raise SystemExit(f"recursion through {function}: stack depth unbounded")
    own = frames.get(function)
    if own is None:
        unknown.add(function)
        own = (0, "unknown")
    if own[1] not in ("static", "unknown") and "bounded" not in own[1]:
        raise SystemExit(f"{function}: unbounded dynamic stack frame ({own[1]})")
    below = [deepest(callee, frames, edges, unknown, stack + (function,)) for callee in edges.get(function, ())]
    return own[0] + max(below, default=0)


def stack_depth(objects):
    # Each object's call graph sits beside it (x.cc.obj -> x.cc.ci). Without one, its functions
    # would count as 0 bytes; a compiler cache restores objects but not their .ci files
    # (lib/CMakeLists.txt keeps it off the runtime).
    ci_files = [os.path.splitext(o)[0] + ".ci" for o in objects]
    missing = [c for c in ci_files if not os.path.exists(c)]
    if not objects or missing:
        sys.exit("no call graph " + (", ".join(missing) or "(no runtime objects)") +
                 ": build the runtime with -fcallgraph-info=su and without a compiler cache")
    frames, labels, edges = call_graph(ci_files)
    roots = {}
    unknown = set()
    for title, label in labels.items():
        for entry in ("safepilco::Controller::step(", "safepilco::Controller::load(",
                      "safepilco::Controller::Controller("):
            if entry in label and title in frames:
                roots[entry.rstrip("(")] = deepest(title, frames, edges, unknown)
    if not roots:
        sys.exit(f"no Controller entry points in the call graph under {ci_dir}")
    return {
        "max_depth_bytes": max(roots.values()),
        "entry_points": roots,
        # Library routines without call-graph data (compiler built-ins, libc/libgcc leaves),
        # counted as 0 bytes.
        "not_measured": sorted(labels.get(name, name) for name in unknown),
        "method": "-fstack-usage frame sizes summed along the deepest path of the -fcallgraph-info=su call graph",
    }


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--emulator", required=True, help="'|'-separated emulator command")
    parser.add_argument("--bench", required=True)
    parser.add_argument("--probe", required=True)
    parser.add_argument("--baseline", required=True)
    parser.add_argument("--size-tool", required=True)
    parser.add_argument("--runtime-objects", required=True, help="the runtime's object files, joined by |")
    parser.add_argument("--board", required=True)
    parser.add_argument("--preset", required=True)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()

    steps, gate = run_bench(args.emulator.split("|"), args.bench)
    size = runtime_size(args.size_tool, args.probe, args.baseline)
    stack = stack_depth(args.runtime_objects.split("|"))
    by_task = {step["task"]: step for step in steps}
    targets = [dict(t, measured=by_task[t["task"]]["instructions"],
                    met=by_task[t["task"]]["instructions"] <= t["max_instructions"]) for t in TARGETS]
    gate20 = [g for g in gate if g["task"] == "SafeCars" and g["points"] == 20]
    if gate20:
        targets.append({"what": "SafeCars (RBF 40) with the predictive gate, M = 20: gate + policy step",
                        "max_instructions": 20000, "measured": gate20[0]["instructions"],
                        "met": gate20[0]["instructions"] <= 20000})
    targets.append({"what": "runtime + loader + gate flash (.text + .rodata), no printf",
                    "max_bytes": FLASH_TARGET_BYTES, "measured": size["flash_bytes"],
                    "met": size["flash_bytes"] <= FLASH_TARGET_BYTES})
    report = {
        "board": args.board,
        "preset": args.preset,
        "command": f"cmake --build --preset {args.preset} --target bench-embedded",
        "counter": "instructions retired under qemu-system-arm -icount shift=0 (SysTick, 40 per tick), "
                   "mean of 100 steps minus the loop around an empty call",
        "steps": steps,
        "predictive_gate": gate,
        "runtime_size": size,
        "stack": stack,
        "targets_cortex_m4f": targets,
    }
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    temporary = args.out + ".tmp"
    with open(temporary, "w") as handle:
        json.dump(report, handle, indent=2)
        handle.write("\n")
    os.replace(temporary, args.out)
    for step in steps:
        print(f"{step['task']:>16} {step['state']}/{step['action']} basis {step['basis']:>2}: "
              f"{step['instructions']:>6} instructions (policy {step['policy_instructions']})")
    for g in gate:
        print(f"{g['task']:>16} predictive gate M = {g['points']:>2}: {g['instructions']:>6} instructions "
              f"(gate {g['gate_instructions']}), blob {g['blob_bytes']} B (model {g['model_bytes']} B)")
    print(f"runtime flash {size['flash_bytes']} B, static RAM {size['static_ram_bytes']} B, "
          f"max stack {stack['max_depth_bytes']} B")
    for target in targets:
        print(f"target {target['what']}: {'met' if target['met'] else 'MISSED'} ({target['measured']})")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
