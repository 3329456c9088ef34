#!/usr/bin/env python3
"""Freezing times at a run's melt thermocouples.

    python3 scripts/probe_times.py RUN_DIR

For every melt probe of RUN_DIR/probes.csv (the case's Probes/Points): when
the melt arrived (first valid sample), when it began to freeze (solid
fraction above 0) and when it was solid (solid fraction 1), and the time
from arrival to solid, the section's freezing time that Chvorinov's rule
t = B (V/A)^2 estimates. Python 3 standard library only.
"""
import csv
import math
import sys


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    with open(sys.argv[1] + "/probes.csv") as f:
        rows = list(csv.DictReader(f))
    names = [c[:-len("_solid_fraction")] for c in rows[0]
             if c.endswith("_solid_fraction")]
    print("probe, arrival_s, first_solid_s, solid_s, arrival_to_solid_s")
    for n in names:
        arrival = first = solid = math.nan
        for r in rows:
            if r.get(n + "_valid", "0") not in ("1", "1.0"):
                continue
            t, fs = float(r["time_s"]), float(r[n + "_solid_fraction"])
            if math.isnan(arrival):
                arrival = t
            if fs > 0 and math.isnan(first):
                first = t
            if fs >= 1 - 1e-9 and math.isnan(solid):
                solid = t
        print("%s, %.3f, %.3f, %.3f, %.3f"
              % (n, arrival, first, solid, solid - arrival))


if __name__ == "__main__":
    main()
