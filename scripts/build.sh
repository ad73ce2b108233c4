#!/usr/bin/env bash
# Configures and builds one CMake preset (default: release -> build/, tool at build/bin/agp).
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
jobs="${AGP_JOBS:-$(nproc)}"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$jobs"
