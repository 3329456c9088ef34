#!/usr/bin/env bash
# Set up (install what is missing, build), run the main case and draw its
# pictures. Results: results/main/ (summary.json, log.txt, *.csv, ParaView
# series *.pvd) and results/main/plots/*.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
case_file=${SPHCAST_MAIN_CASE:-input/gravity_plate_2d.prm}
[ -f "$case_file" ] || case_file=input/dam_break_2d.prm
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
build/apps/sphcast run "$case_file" --output results/main "$@"
python3 scripts/plot_run.py results/main
echo "main case $case_file: results in results/main, pictures in results/main/plots"
