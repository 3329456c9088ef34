#!/usr/bin/env python3
"""Regenerate the benchmark tables of docs/performance.md and docs/verification.md.

    python3 scripts/update_docs.py BENCH_DIR [--docs DOCS_DIR]

Reads BENCH_DIR/bench.json (written by `sphcast bench`, with the machine and
the command in "meta") and rewrites the text between the marker comments

    <!-- bench:NAME:begin -->  ...  <!-- bench:NAME:end -->

in the docs; everything outside the markers is hand-written and stays. A
block whose markers are missing is appended at the end of its file (once;
later runs replace it in place). Each block states the command, the machine
(CPU, cores, memory, load average) and the date of the results it shows.
Standard library only.
"""

import argparse
import json
import os
import re
import sys

# (file, block, title, benchmarks, columns per benchmark or None for all)
PERFORMANCE = [
    ("timings", "Speed of the verification sweeps", [
        ("poiseuille", ["n_across", "n_particles", "steps", "wall_time_s", "particle_steps_per_second", "peak_memory_bytes"]),
        ("dam_break", ["n_per_width", "n_particles", "steps", "wall_time_s", "particle_steps_per_second", "peak_memory_bytes"]),
        ("slab_conduction", ["n_across", "n_particles", "steps", "wall_time_s", "particle_steps_per_second", "peak_memory_bytes"]),
        ("stefan", ["stefan_number", "n_across", "n_particles", "steps", "wall_time_s", "particle_steps_per_second", "peak_memory_bytes"]),
        ("coupled_half_spaces", ["dp_m", "n_particles", "n_dofs", "sph_steps", "fem_steps", "wall_time_s", "particle_steps_per_second", "dof_steps_per_second", "peak_memory_bytes"]),
        ("coupled_half_spaces_coupling_step", ["sub_steps", "coupling_step_s", "sph_steps", "fem_steps", "wall_time_s", "particle_steps_per_second", "dof_steps_per_second"]),
        ("fem_manufactured", ["degree", "cells_per_side", "n_dofs", "wall_time_s", "dof_steps_per_second", "peak_memory_bytes"]),
    ]),
    ("scaling", "Scaling: threads, particles, DoFs, MPI ranks", [
        ("sph_throughput", ["dim", "n_particles", "threads", "particle_steps_per_second", "particle_steps_per_second_per_thread", "interactions_per_second", "bytes_per_particle", "peak_memory_bytes"]),
        ("mould_fem_ranks", ["dim", "ranks", "n_dofs", "seconds_per_step", "cg_iterations", "dof_steps_per_second", "peak_memory_bytes"]),
    ]),
    ("profile", "Profile of the coupled gravity plate", [
        ("profile", ["section", "seconds", "share"]),
    ]),
]
VERIFICATION = [
    ("accuracy", "Error against resolution and wall time (`sphcast bench`)", [
        ("poiseuille", ["n_across", "dp_m", "wall_time_s", "l2_error"]),
        ("dam_break", ["n_per_width", "dp_m", "wall_time_s", "front_error", "front_speed_error", "residual_height_error"]),
        ("slab_conduction", ["n_across", "dp_m", "wall_time_s", "l2_error", "max_error"]),
        ("stefan", ["stefan_number", "n_across", "wall_time_s", "front_error"]),
        ("coupled_half_spaces", ["dp_m", "mould_cells", "sub_steps", "dt_coupling_s", "wall_time_s", "surface_temperature_error", "flux_error"]),
        ("coupled_half_spaces_coupling_step", ["dp_m", "sub_steps", "coupling_step_s", "wall_time_s", "surface_temperature_error", "flux_error"]),
        ("fem_manufactured", ["degree", "cells_per_side", "n_dofs", "wall_time_s", "l2_error"]),
    ]),
    ("stability", "Hard-case stability suite (`sphcast bench stability`)", [
        ("stability", ["check", "passed", "value", "limit", "wall_time_s"]),
    ]),
]


def fmt(v, col=""):
    if isinstance(v, str):
        return v.replace("|", "\\|")
    if isinstance(v, bool):
        return "yes" if v else "no"
    if v is None:
        return "–"
    if col == "passed":
        return "pass" if v >= 0.5 else "**FAIL**"
    if col == "share":
        return f"{100 * v:.1f} %"
    if col.endswith("_bytes"):
        return f"{v / 2**20:.1f}"
    if float(v).is_integer() and abs(v) < 1e7:
        return f"{int(v)}"
    return f"{v:.3g}"


def header(col):
    if col.endswith("_bytes"):
        return col[: -len("_bytes")] + " [MiB]"
    return col


def table(rows, cols):
    if not rows:
        return "(no rows)\n"
    if cols is None:
        cols = list(rows[0].keys())
    cols = [c for c in cols if any(c in r for r in rows)]
    out = "| " + " | ".join(header(c) for c in cols) + " |\n"
    out += "|" + "---|" * len(cols) + "\n"
    for r in rows:
        out += "| " + " | ".join(fmt(r.get(c), c) for c in cols) + " |\n"
    return out


def command_text(command):
    """The benchmark command as the docs show it: an absolute output folder
    (a machine's own path) is written as BENCH_DIR."""
    return re.sub(r"(--output[ =])/\S+", r"\1BENCH_DIR", command)


def provenance(meta):
    m = meta.get("machine", {})
    mem = m.get("memory_bytes")
    mem = f", {mem / 2**30:.0f} GiB" if mem else ""
    load = meta.get("load_average_start"), meta.get("load_average_end")
    loads = "/".join(f"{x:.1f}" for x in load if isinstance(x, (int, float)) and x >= 0)
    return (f"Command: `{command_text(meta.get('command', '?'))}` ({meta.get('date', '?')}). "
            f"Machine: {m.get('cpu', '?')}, {m.get('cores', '?')} cores{mem}"
            + (f", load average {loads} (start/end)" if loads else "") + ".\n")


def block(doc, spec):
    name, title, benches = spec
    text = f"### {title}\n\n"
    metas = doc.get("meta_of", {})
    shown = []
    for bench, cols in benches:
        rows = doc.get("benchmarks", {}).get(bench)
        if rows is None:
            continue
        meta = metas.get(bench, doc.get("meta", {}))
        text += f"`{bench}`: " + provenance(meta) + "\n"
        if isinstance(rows, dict) and "error" in rows:
            text += f"Failed: {rows['error']}\n\n"
            continue
        text += table(rows, cols) + "\n"
        if bench == "profile" and rows and "wall_time_s" in rows[0]:
            r = rows[0]
            text += (f"Run: {r['end_time_s']:.3g} s simulated in {r['wall_time_s']:.3g} s wall, "
                     f"{int(r['steps'])} SPH steps, {int(r['particles'])} particles at the end, "
                     f"{int(r['mould_dofs'])} mould DoFs (child `sphcast run`, its summary.json "
                     "`profile`). Groups first, then the raw sections.\n\n")
        shown.append(bench)
    if not shown:
        return None
    text += ("Generated by `python3 scripts/update_docs.py BENCH_DIR` from "
             "`bench.json`; do not edit between the markers.\n")
    return name, text


def update(path, blocks):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    for name, body in blocks:
        begin, end = f"<!-- bench:{name}:begin -->", f"<!-- bench:{name}:end -->"
        new = f"{begin}\n{body}{end}"
        pat = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.S)
        if pat.search(text):
            text = pat.sub(lambda _: new, text)
        else:
            text = text.rstrip("\n") + "\n\n" + new + "\n"
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("bench", help="the folder `sphcast bench` wrote")
    ap.add_argument("--docs", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs"))
    a = ap.parse_args()
    path = os.path.join(a.bench, "bench.json")
    if not os.path.exists(path):
        sys.exit(f"update_docs.py: no {path}")
    with open(path, encoding="utf-8") as f:
        doc = json.load(f)
    for fname, specs in (("performance.md", PERFORMANCE), ("verification.md", VERIFICATION)):
        blocks = [b for b in (block(doc, s) for s in specs) if b]
        if blocks:
            update(os.path.join(a.docs, fname), blocks)
            print(f"{fname}: {', '.join(n for n, _ in blocks)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
