#!/usr/bin/env python3
"""Fills docs/RESULTS.md's generated sections from results/report (report.md, report.json).

The page's prose lives in results/RESULTS.template.md; the tables come from `safepilco report`,
so the page is regenerated with `bash results/collect` followed by this script."""
import json
import pathlib
import re

root = pathlib.Path(__file__).resolve().parent.parent
report_md = (root / "results/report/report.md").read_text()
report = json.loads((root / "results/report/report.json").read_text())
page = (root / "results/RESULTS.template.md").read_text()

TASKS = ["mountain-car", "inverted-pendulum", "pendulum-swingup", "double-pendulum", "swimmer",
         "safe-cars", "bas", "safe-swimmer"]
# Python reference per-run times (environments.md section 11.3).
REFERENCE = {"mountain-car": "< 30 min", "inverted-pendulum": "< 30 min", "pendulum-swingup": "1-2 h",
             "double-pendulum": "3-5 h", "swimmer": "about 1 h (Tesla V100)"}


def section_table(title_prefix):
    """The first Markdown table after the heading that starts with title_prefix."""
    at = report_md.index("## " + title_prefix)
    lines = report_md[at:].splitlines()[1:]
    table = []
    for line in lines:
        if line.startswith("|"):
            table.append(line)
        elif table:
            break
    return "\n".join(table)


def status():
    parts = []
    for task in TASKS:
        n = report["tasks"].get(task, {}).get("summary", {}).get("wall_time_s", {}).get("n", 0)
        parts.append(f"{task} {n}/10")
    return "complete runs per task: " + ", ".join(parts) + "."


def times():
    rows = ["| Task | Runs | Wall time per run (s) | Per iteration (s) | CPU time per run (s, runs that recorded it) "
            "| Python reference per run |",
            "|---|---:|---:|---:|---:|---|"]
    for task in TASKS:
        s = report["tasks"].get(task, {}).get("summary")
        if not s:
            rows.append(f"| {task} | 0 | not run yet | | | {REFERENCE.get(task, '–')} |")
            continue
        w, it = s["wall_time_s"], s["seconds_per_iteration"]
        cpu = s.get("cpu_time_s")
        cpu_text = f"{cpu['mean']:.0f} ± {cpu['std']:.0f} ({cpu['n']})" if cpu else "–"
        rows.append(f"| {task} | {w['n']} | {w['mean']:.0f} ± {w['std']:.0f} | {it['mean']:.1f} ± {it['std']:.1f} | "
                    f"{cpu_text} | {REFERENCE.get(task, '–')} |")
    return "\n".join(rows)


page = page.replace("INCOMPLETE_STATUS", status())
page = page.replace("TABLE2", section_table("Constrained tasks"))
page = page.replace("PLAIN_TABLE", section_table("Unconstrained tasks"))
page = page.replace("TIMES", times())
(root / "docs/RESULTS.md").write_text(page)
