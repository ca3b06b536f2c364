#!/usr/bin/env bash
# One-command set-up: installs the Debian packages granflow needs (scripts/install-deps.sh),
# configures and builds in Release (build/), and runs the default case into runs/<case-name>/.
# Idempotent: run it again after pulling changes. Needs root or sudo for the package step.
set -euo pipefail
cd "$(dirname "$0")"
default_case=cases/zalesak_disk.yaml

./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
# --force only ever empties a granflow run folder (one holding manifest.yaml), never other data.
./build/granflow run "$default_case" --force
echo "setup: done. Results in runs/$(basename "$default_case" .yaml)/ (open fields.pvd in ParaView)."
