#!/usr/bin/env bash
# The main job of the README: installs the Debian packages, builds the release preset (tool at
# build/bin/agp) and runs the collision check of the default humanoid scene against FCL.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh release
./build/bin/agp check --scenario scenarios/humanoid_bookshelf.yaml --samples 100000 --compare-fcl
