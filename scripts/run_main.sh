#!/usr/bin/env bash
# The main job of the README: installs the Debian packages, builds the release preset (tool at
# build/bin/agp) and reruns the thesis's experiment (Jiang 2007, 2.4): scenarios (a)-(d), 200
# consecutive tasks each, AGP against RRT-Connect with a 5 s limit, then prints Table 2.1's
# layout with the thesis's figures beside ours. Results (summary.json, tasks.csv, report.md,
# time_per_task.svg per scenario) stay in build/thesis/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh release
out="${AGP_OUT:-build/thesis}"
tasks="${AGP_TASKS:-200}"
for s in a b c d; do
  ./build/bin/agp bench --scenario "scenarios/thesis_$s.yaml" --tasks "$tasks" --seed 1 \
    --time-limit 5 --planners rrtconnect,agp --out "$out/thesis_$s"
done
./build/bin/agp report --thesis "$out/thesis_a" "$out/thesis_b" "$out/thesis_c" "$out/thesis_d"
