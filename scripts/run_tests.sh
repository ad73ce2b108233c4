#!/usr/bin/env bash
# The test command of the README and of CI: installs the Debian packages, builds the release
# preset (tool at build/bin/agp) and runs the whole suite. AGP_ASAN=1 also builds the asan
# preset and runs the same suite under AddressSanitizer + UndefinedBehaviorSanitizer (off by
# default: two full builds do not fit CI's 90 minutes on 2 cores).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
if [ ! -d ../shared/data ]; then
  echo "run_tests: ../shared/data is missing (the third-party data beside the checkout)" >&2
  exit 2
fi
bash scripts/build.sh release
ctest --preset release -j "$(nproc)"
if [ "${AGP_ASAN:-0}" = "1" ]; then
  bash scripts/build.sh asan
  ctest --preset asan -j "$(nproc)"
fi
