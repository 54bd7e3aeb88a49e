#!/usr/bin/env python3
"""bench.embedded_report_refuses_missing_call_graph: the stack-depth report stops, naming the
file, when a runtime object has no .ci call graph beside it (what a compiler cache leaves), rather
than counting that object's functions as 0 bytes."""
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import embedded_report  # noqa: E402

failures = 0
with tempfile.TemporaryDirectory() as tmp:
    obj = os.path.join(tmp, "crc32.cc.obj")
    open(obj, "wb").close()
    try:
        embedded_report.stack_depth([obj])
        message = "returned"
    except SystemExit as stop:
        message = str(stop.code)
    expected = f"no call graph {os.path.join(tmp, 'crc32.cc.ci')}"
    if not message.startswith(expected) or "without a compiler cache" not in message:
        print(f"FAIL: an object without its .ci: got {message!r}")
        failures += 1
    else:
        print(f"ok: {message}")
sys.exit(failures)
