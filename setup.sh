#!/usr/bin/env bash
# One-command set-up: installs the Debian packages granflow needs (scripts/install-deps.sh),
# configures and builds in Release (build/), makes the Python package importable, runs the default case (a dry granular dam break, about
# a minute on 2 cores) into runs/<case-name>/ and plots its profiles to runs/<case-name>/profiles.png.
# Idempotent: run it again after pulling changes. Needs root or sudo for the package step.
set -euo pipefail
cd "$(dirname "$0")"
default_case=cases/evangelista_sand_b_h02.yaml

./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./scripts/install-python.sh build   # import granflow in python3, no PYTHONPATH
# --force only ever empties a granflow run folder (one holding manifest.yaml), never other data.
./build/granflow run "$default_case" --force
run_folder=runs/$(basename "$default_case" .yaml)
./scripts/plot_run.py "$run_folder" --title "Evangelista et al. sand B, H0 = 0.2 m (constant friction)"
echo "setup: done. Results in $run_folder/ (open fields.pvd in ParaView; profiles.png is the plot)."
