#!/usr/bin/env python3
"""Regenerates the measured blocks of docs/benchmarks.md from the project's own benchmarks.

Every block between `<!-- generated: NAME -->` and `<!-- end: NAME -->` is replaced by tables
made from the outputs of the command shown in the block (Google Benchmark JSON or `agp bench`
result folders turned into tables by `agp report`). Nothing in a block is typed by hand; the
prose around the blocks interprets them.

    python3 scripts/update_benchmarks.py                 # every block
    python3 scripts/update_benchmarks.py collision mocap # some blocks
    AGP_TASKS=50 python3 scripts/update_benchmarks.py planning   # a quicker planning run

Blocks: collision kinematics mocap taskdb nn planning sensitivity threshold blocked seeds
replay smoothing trees targets.
Run from a release build (`bash scripts/build.sh release`); the tools are taken from build/bin.
"""

import csv
import datetime
import json
import os
import platform
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, os.environ.get("AGP_BUILD", "build"), "bin")
DOC = os.path.join(ROOT, "docs", "benchmarks.md")
OUT = os.path.join(ROOT, os.environ.get("AGP_BUILD", "build"), "benchmarks")
TASKS = int(os.environ.get("AGP_TASKS", "200"))
MIN_TIME = os.environ.get("AGP_MIN_TIME", "1")


def machine():
    model = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    desc = f"{model}, {os.cpu_count()} logical cores, {platform.system()} {platform.release()}"
    # The collision kernel's width: the collision checks the blocks count depend on it.
    try:
        out = subprocess.run([os.path.join(BIN, "agp"), "--version"], capture_output=True,
                             text=True, check=True).stdout
        m = re.search(r"collision kernel .+ \(\d+ lanes\)", out)  # as agp bench's machine
        if m:
            desc += ", " + m.group(0)
    except (OSError, subprocess.CalledProcessError):
        pass
    return desc


def git_sha():
    try:
        return subprocess.run(["git", "-C", ROOT, "describe", "--always", "--dirty", "--abbrev=12"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def stamp(commands):
    lines = [f"Measured {datetime.date.today().isoformat()} on {machine()}, git {git_sha()}, "
             "release build, one thread. Commands:", ""]
    lines += ["    " + c for c in commands]
    return "\n".join(lines) + "\n"


def run(cmd):
    print("+", " ".join(cmd), file=sys.stderr, flush=True)
    return subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True, text=True).stdout


def short(cmd):
    return " ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c for c in cmd)


def si(v):
    for unit, scale in (("G", 1e9), ("M", 1e6), ("k", 1e3)):
        if abs(v) >= scale:
            return f"{v / scale:.3g} {unit}"
    return f"{v:.3g}"


def gbench_block(binary, extra=(), note=""):
    os.makedirs(OUT, exist_ok=True)
    cmd = [os.path.join(BIN, binary), f"--benchmark_min_time={MIN_TIME}",
           "--benchmark_repetitions=3", "--benchmark_report_aggregates_only=true",
           "--benchmark_format=json", *extra]
    data = json.loads(run(cmd))
    with open(os.path.join(OUT, binary + ".json"), "w") as f:
        json.dump(data, f, indent=1)
    rows = [b for b in data["benchmarks"] if b.get("aggregate_name", "median") == "median"]
    skip = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads",
            "iterations", "real_time", "cpu_time", "time_unit", "family_index",
            "per_family_instance_index", "aggregate_name", "aggregate_unit", "items_per_second",
            "label", "bytes_per_second", "error_occurred", "error_message"}
    out = ["| benchmark | CPU time | items/s (CPU) | counters |", "|---|---:|---:|---|"]
    for b in rows:
        counters = ", ".join(f"{k} {si(v)}" for k, v in b.items()
                             if k not in skip and isinstance(v, (int, float)))
        label = b.get("label", "")
        name = b["run_name"] if "run_name" in b else b["name"]
        ips = si(b["items_per_second"]) if "items_per_second" in b else "-"
        out.append(f"| `{name}`{' ' + label if label else ''} | {b['cpu_time']:.4g} "
                   f"{b['time_unit']} | {ips} | {counters} |")
    return stamp([short(cmd)]) + note + "\nMedian of 3 repetitions.\n\n" + "\n".join(out) + "\n"


def bench_dirs(scenarios, planners, extra=(), tag="", seed=1):
    dirs, cmds = [], []
    for s in scenarios:
        d = os.path.join(OUT, (tag + "_" if tag else "") + s)
        cmd = [os.path.join(BIN, "agp"), "bench", "--scenario", f"scenarios/{s}.yaml", "--tasks",
               str(TASKS), "--seed", str(seed), "--time-limit", "5", "--planners", planners,
               "--out", d, "--quiet", *extra]
        run(cmd)
        dirs.append(d)
        cmds.append(short(cmd))
    return dirs, cmds


THESIS = ["thesis_a", "thesis_b", "thesis_c", "thesis_d"]
ALL = "rrtconnect,agp,ompl-rrtconnect,ompl-lightning,ompl-thunder"


def planning_block():
    dirs, cmds = bench_dirs(THESIS + ["unstructured", "humanoid_bookshelf"], ALL)
    thesis = run([os.path.join(BIN, "agp"), "report", "--thesis", *dirs[:4]])
    full = run([os.path.join(BIN, "agp"), "report", *dirs])
    strip = lambda text: text.split("\nMachine:")[0].rstrip() + "\n"
    writes, experience = [], []
    for d in dirs:
        with open(os.path.join(d, "summary.json")) as f:
            for p in json.load(f)["planners"]:
                if p["planner"] == "agp":
                    name = os.path.basename(d)
                    writes.append(f"{name} {p.get('background_write_s', 0):.3f} s")
                    parts = [p.get(k, 0.0) for k in ("pick_time_s", "extract_time_s",
                                                     "insert_time_s")]
                    total = p["total_time_s"]
                    experience.append(
                        f"{name} {sum(parts) / total:.0%} ({parts[0]:.3f} / {parts[1]:.3f} / "
                        f"{parts[2]:.3f} s of {total:.3f} s)" if total > 0 else f"{name} -")
    note = ("\nAGP's task database commits on its writer thread (write-behind, docs/agp.md), "
            "outside the per-task times below; the writer's total time per run: " +
            ", ".join(writes) + ".\n\nAGP's own experience work within its per-task times "
            "(picking the examples with the relevant obstacles / extracting the attractors / "
            "inserting the task; summary.json `pick_time_s`, `extract_time_s`, "
            "`insert_time_s`), share of its total: " + ", ".join(experience) + ".\n")
    return (stamp(cmds + ["build/bin/agp report [--thesis] <the folders above>"]) + note +
            "\n#### Table 2.1, thesis beside ours\n\n" + strip(thesis) +
            "\n#### Every planner\n\n" + strip(full) + checks_split(dirs[:4]))


def ours_by_planner(d):
    """The rows of a run's tasks.csv for RRT-Connect and for AGP, in that order."""
    with open(os.path.join(d, "tasks.csv")) as f:
        tasks = list(csv.DictReader(f))
    return {name: [t for t in tasks if t["planner"] == name] for name in ("rrtconnect", "agp")}


def checks_split(dirs):
    """Where our planners' collision checks go (tasks.csv of the runs above), and what that
    leaves of the 0.5 target: the shared part (fine re-validation and post-processing) alone,
    AGP's over RRT-Connect's total, is the ratio AGP would reach with a search of no checks."""
    rows = ["| scene | planner | checks/task | search proper | fine re-validation | "
            "post-processing | re-validation + post-processing | AGP's of them / RRT-Connect total |",
            "|---|---|---:|---:|---:|---:|---:|---:|"]
    for d in dirs:
        means = {}
        for name, mine in ours_by_planner(d).items():
            n = max(len(mine), 1)
            total = sum(int(t["collision_checks"]) for t in mine) / n
            search = sum(int(t["search_collision_checks"]) for t in mine) / n
            valid = sum(int(t["validation_collision_checks"]) for t in mine) / n
            means[name] = (total, search - valid, valid, total - search)
        for name in ("rrtconnect", "agp"):
            total, proper, valid, post = means[name]
            bound = (f"{(means['agp'][2] + means['agp'][3]) / means['rrtconnect'][0]:.2f}"
                     if name == "agp" and means["rrtconnect"][0] > 0 else "")
            rows.append(f"| {os.path.basename(d)} | {name} | {total:.0f} | {proper:.0f} | "
                        f"{valid:.0f} | {post:.0f} | {(valid + post) / max(total, 1):.0%} | "
                        f"{bound} |")
    return ("\n#### Where the checks go\n\nMeans per task from the runs' tasks.csv: the tree "
            "search proper (`search_collision_checks` - `validation_collision_checks`), the fine "
            "re-validation of its candidate paths (`validation_collision_checks`) and the "
            "post-processing with the re-validation of the edges it made (`collision_checks` - "
            "`search_collision_checks`). The last column is the AGP / RRT-Connect checks ratio "
            "that AGP would reach with a search of no checks at all.\n\n" + "\n".join(rows) +
            "\n" + time_split(dirs))


def time_split(dirs):
    """The same runs' time per phase (tasks.csv `search_time_s`, `simplify_time_s` and AGP's
    `pick_time_s`, `extract_time_s`, `insert_time_s`): the part of AGP's time outside its tree
    search over RRT-Connect's total is the time ratio AGP would reach with a search of no time."""
    rows = ["| scene | planner | total s | tree search s | post-processing s | "
            "experience s | AGP's outside the search / RRT-Connect total |",
            "|---|---|---:|---:|---:|---:|---:|"]
    for d in dirs:
        sums = {}
        for name, mine in ours_by_planner(d).items():
            def col(k, rows=mine):
                return sum(float(t.get(k) or 0.0) for t in rows)
            sums[name] = (col("time_s"), col("search_time_s"), col("simplify_time_s"),
                          col("pick_time_s") + col("extract_time_s") + col("insert_time_s"))
        for name in ("rrtconnect", "agp"):
            total, search, post, experience = sums[name]
            bound = (f"{(total - search) / sums['rrtconnect'][0]:.2f}"
                     if name == "agp" and sums["rrtconnect"][0] > 0 else "")
            rows.append(f"| {os.path.basename(d)} | {name} | {total:.3f} | {search:.3f} | "
                        f"{post:.3f} | {experience:.3f} | {bound} |")
    return ("\n#### Where the time goes\n\nSums over the 200 tasks from the same tasks.csv: "
            "the tree search (`search_time_s`, the fine re-validation of its candidate paths "
            "included), the post-processing with its re-validation (`simplify_time_s`) and, for "
            "AGP, picking the examples, extracting the attractors and inserting the task "
            "(`pick_time_s` + `extract_time_s` + `insert_time_s`). The last column is the AGP / "
            "RRT-Connect time ratio that AGP would reach with a tree search of no time at "
            "all.\n\n" + "\n".join(rows) + "\n")


# The main settings the thesis leaves open (docs/agp.md), each varied alone around the scene's
# settings (the library defaults where its file sets none).
SENSITIVITY = [
    ("max_distance", ["1", "2", "4", "8", "1e9"]),
    ("h1", ["0.5", "1", "2"]),
    ("h2", ["0", "1", "4", "16"]),
    ("obstacle_range", ["0.25", "0.5", "1"]),
    ("max_per_frame", ["1", "4", "0"]),
    ("threshold1", ["0.3", "1", "3"]),
    ("threshold2", ["0.1", "0.25", "0.5"]),
    ("radius_factor", ["1.2", "1.5", "2.5"]),
    ("line_tolerance", ["0.005", "0.02", "0.08"]),
]
# thesis_a repeats one init and goal (only the obstacle term tells its tasks apart); thesis_c
# draws both anew, so h1 and the configuration part of the threshold show there.
SENSITIVITY_SCENES = os.environ.get("AGP_SENSITIVITY_SCENES", "thesis_a,thesis_c").split(",")


def agp_run(scene, key, value, tag):
    """One `agp bench --planners agp --agp KEY=VALUE` run (key None: no --agp; a list of
    KEY=VALUE texts: all of them): its summary and its command."""
    if key is None:
        extra = []
    elif isinstance(key, list):
        extra = ["--agp", *key]
    else:
        extra = ["--agp", f"{key}={value}"]
    d, c = bench_dirs([scene], "agp", extra=extra, tag=tag)
    with open(os.path.join(d[0], "summary.json")) as f:
        return json.load(f)["planners"][0], c


def sensitivity_block():
    base, cmds = bench_dirs(SENSITIVITY_SCENES, "rrtconnect,agp", tag="sens_base")
    rrt, ref_checks = {}, {}
    for s, d in zip(SENSITIVITY_SCENES, base):
        with open(os.path.join(d, "summary.json")) as f:
            p = {x["planner"]: x for x in json.load(f)["planners"]}
        rrt[s] = p["rrtconnect"]["total_time_s"]
        ref_checks[s] = p["rrtconnect"]["mean_collision_checks"]
    rows = ["| setting | value | " + " | ".join(SENSITIVITY_SCENES) + " |",
            "|---|---:|" + "---:|" * len(SENSITIVITY_SCENES)]
    for key, values in SENSITIVITY:
        for v in values:
            cells = []
            for s in SENSITIVITY_SCENES:
                p, c = agp_run(s, key, v, f"sens_{key}_{v}")
                cmds += c
                cells.append(f"{p['mean_collision_checks'] / ref_checks[s]:.2f} "
                             f"({p['total_time_s'] / rrt[s]:.2f}; {p['p99_ms']:.2f} ms; "
                             f"{100 * p['success_rate']:.1f} %; {p['db_entries']})")
            rows.append(f"| {key} | {v} | " + " | ".join(cells) + " |")
    rows.append("| RRT-Connect checks/task, total s | | " + " | ".join(
        f"{ref_checks[s]:.0f}, {rrt[s]:.3f}" for s in SENSITIVITY_SCENES) + " |")
    note = (f"\n{TASKS} tasks, seed 1, 5 s limit. RRT-Connect runs once per scene, in the first "
            "run; each row is one AGP run per scene with one setting changed from the scene "
            "file's (the library default where the file sets none). Each cell: AGP checks per "
            "task / RRT-Connect's (independent of the machine's speed; the ranking to read), "
            "then (AGP total time / RRT-Connect's, separate processes; AGP's p99 per task; "
            "success; database entries at the end).\n\n")
    return (stamp(cmds[:len(SENSITIVITY_SCENES)] + ["... one run per row and scene, --agp "
                                                    "KEY=VALUE"]) + note + "\n".join(rows) + "\n")


# The similarity threshold on every thesis scene and the unstructured one: the setting the
# scenario files tune (their `agp:` maps); the command line's --agp overrides the file's.
THRESHOLDS = ["2", "4", "8", "16"]


def threshold_block():
    scenes = THESIS + ["unstructured"]
    base, cmds = bench_dirs(scenes, "rrtconnect", tag="thr_base")
    rrt = {}
    for s, d in zip(scenes, base):
        with open(os.path.join(d, "summary.json")) as f:
            rrt[s] = json.load(f)["planners"][0]["total_time_s"]
    head = "| max_distance | " + " | ".join(scenes) + " |"
    rows = [head, "|---:|" + "---:|" * len(scenes)]
    cells = {v: [] for v in THRESHOLDS}
    for s in scenes:
        for v in THRESHOLDS:
            p, c = agp_run(s, "max_distance", v, f"thr_{v}")
            cmds += c
            cells[v].append(f"{p['total_time_s'] / rrt[s]:.2f} ({p['median_ms']:.2f} ms, "
                            f"{p['mean_collision_checks']:.0f}, {p['db_entries']})")
    for v in THRESHOLDS:
        rows.append(f"| {v} | " + " | ".join(cells[v]) + " |")
    rows.append("| RRT-Connect total s | " + " | ".join(f"{rrt[s]:.4g}" for s in scenes) + " |")
    note = (f"\n{TASKS} tasks, seed 1, 5 s limit. Each cell: AGP total time / RRT-Connect total "
            "time (RRT-Connect run just before, alone), then AGP's median per task, mean "
            "collision checks per task and database entries at the end.\n\n")
    return (stamp(cmds[:1] + ["... one per scene, then per scene and value:", cmds[len(scenes)],
                              "..."]) + note + "\n".join(rows) + "\n")


# What a tree does with a blocked attractor and how many examples guide a query
# (guided_planning.hpp, docs/agp.md): the thesis literal (skip_blocked=0: one example, uniform
# once blocked) against the defaults and one change from them per row, on every thesis scene.
# Algorithm 2 as the thesis writes it: one example, a blocked attractor kept until the uniform
# tree comes within threshold2, uniform once past the last attractor, line 11's test on every
# iteration (no CONNECT).
LITERAL = ["skip_blocked=0", "max_examples=1", "aim_at_other_root=0", "connect_when_uniform=0"]
BLOCKED = [(LITERAL, None), ("skip_blocked", "0"), ("max_examples", "1"), ("blocked_uniform_iterations", "0"),
           ("blocked_uniform_iterations", "128"), ("max_examples", "3"), ("max_examples", "6"),
           ("recycle_iterations", "0"), ("recycle_iterations", "512"),
           (None, None)]  # the last row: the scene files' settings, nothing overridden


def blocked_block():
    base, cmds = bench_dirs(THESIS, "rrtconnect", tag="blk_base")
    rrt = {}
    for s, d in zip(THESIS, base):
        with open(os.path.join(d, "summary.json")) as f:
            rrt[s] = json.load(f)["planners"][0]["total_time_s"]
    rows = ["| setting | " + " | ".join(THESIS) + " |", "|---|" + "---:|" * len(THESIS)]
    for key, v in BLOCKED:
        cells = []
        for s in THESIS:
            tag = ("blk_literal" if isinstance(key, list) else
                   f"blk_{key}_{v}" if key is not None else "blk_scene")
            p, c = agp_run(s, key, v, tag)
            cmds += c
            cells.append(f"{p['total_time_s'] / rrt[s]:.2f} ({p['p99_ms']:.1f} ms, "
                         f"{p['mean_collision_checks']:.0f})")
        label = ("scene files' settings" if key is None else
                 "Algorithm 2 literally: " + ", ".join(key) if isinstance(key, list) else
                 f"{key}={v}")
        rows.append(f"| {label} | " + " | ".join(cells) + " |")
    rows.append("| RRT-Connect total s | " + " | ".join(f"{rrt[s]:.4g}" for s in THESIS) + " |")
    note = (f"\n{TASKS} tasks, seed 1, 5 s limit. Each cell: AGP total time / RRT-Connect total "
            "time (RRT-Connect run just before, alone), then AGP's p99 per task and mean "
            "collision checks per task. The scene files' own settings apply besides the row's "
            "(thesis_b, c, d: their max_distance; thesis_c and d: 6 examples); the library "
            "defaults are 32 blocked uniform iterations, 3 examples and examples taken again "
            "after 128 uniform iterations (recycle_iterations, doubling; 0: never).\n\n")
    return (stamp(cmds[:1] + ["... one per scene, then per scene and row:", cmds[len(THESIS)],
                              "..."]) + note + "\n".join(rows) + "\n")


# Further task sequences of the thesis scenes: the planning block's figures are for seed 1.
# Path quality against its price: the default post-processing (vertex shortcutting), partial
# shortcuts, Laplacian smoothing and both, both planners in the same runs, with OMPL
# RRTConnect's simplified paths (the planning block's runs) for reference.
POST = [("shortcuts (default)", "smooth_off", []),
        ("--partial-shortcuts 100", "partial", ["--partial-shortcuts", "100"]),
        ("--smooth", "smooth_on", ["--smooth"]),
        ("--smooth --partial-shortcuts 100", "smooth_partial",
         ["--smooth", "--partial-shortcuts", "100"])]


def smoothing_block():
    runs, cmds = [], []
    for label, tag, extra in POST:
        dirs, c = bench_dirs(THESIS, "rrtconnect,agp", extra=extra, tag=tag)
        runs.append(dirs)
        cmds += c
    rows = ["| scene | planner | post-processing | path (joint) | x OMPL | path (EE, m) | "
            "checks per task | total s |",
            "|---|---|---|---:|---:|---:|---:|---:|"]
    for i, s in enumerate(THESIS):
        peers = load_summary(s) or {}
        o = peers.get("ompl-rrtconnect")
        ref = o["mean_path_length_joint"] if o else None
        if o:
            rows.append(f"| {s} | ompl-rrtconnect | OMPL PathSimplifier | "
                        f"{o['mean_path_length_joint']:.2f} | 1.00 | "
                        f"{o['mean_path_length_ee_m']:.2f} | {o['mean_collision_checks']:.0f} | "
                        f"{o['total_time_s']:.3f} |")
        for name in ("rrtconnect", "agp"):
            for (label, _, _), dirs in zip(POST, runs):
                with open(os.path.join(dirs[i], "summary.json")) as f:
                    x = {p["planner"]: p for p in json.load(f)["planners"]}[name]
                ratio = f"{x['mean_path_length_joint'] / ref:.2f}" if ref else "-"
                rows.append(f"| {s} | {name} | {label} | {x['mean_path_length_joint']:.2f} | "
                            f"{ratio} | {x['mean_path_length_ee_m']:.2f} | "
                            f"{x['mean_collision_checks']:.0f} | {x['total_time_s']:.3f} |")
    note = (f"\n{TASKS} tasks, seed 1, 5 s limit; means per task, total time over the sequence; "
            "the same raw paths in every row of a planner. `x OMPL`: joint-space path length "
            "over OMPL RRTConnect's, whose row (search and PathSimplifier) is read from the "
            "planning block's runs (`build/benchmarks/<scene>`; absent when they are).\n\n")
    return stamp(cmds[:1] + ["... one per scene, then the same with each option:",
                             cmds[len(THESIS)], "..."]) + note + "\n".join(rows) + "\n"


SEEDS = [int(x) for x in os.environ.get("AGP_SEEDS", "2 3 4 5").split()]


def seeds_block():
    cmds, rows = [], []
    head = ["| scene | " + " | ".join(f"seed {k}" for k in SEEDS) + " | all seeds |",
            "|---|" + "---:|" * (len(SEEDS) + 1)]
    hard = []  # RRT-Connect's own work per task: how hard each sequence is (issue 3)
    for s in THESIS:
        cells, tot = [], {"agp": 0.0, "rrt": 0.0, "agp_c": 0.0, "rrt_c": 0.0, "ok": 0, "n": 0}
        hard_cells = []
        for k in SEEDS:
            d, c = bench_dirs([s], "rrtconnect,agp", tag=f"seed{k}", seed=k)
            cmds += c
            with open(os.path.join(d[0], "summary.json")) as f:
                p = {x["planner"]: x for x in json.load(f)["planners"]}
            a, r = p["agp"], p["rrtconnect"]
            cells.append(f"{a['total_time_s'] / r['total_time_s']:.2f} "
                         f"({a['mean_collision_checks'] / r['mean_collision_checks']:.2f}; "
                         f"{a['solved']}/{r['solved']}; {a['p99_ms']:.1f} ms)")
            hard_cells.append(f"{r['mean_collision_checks']:.0f} ({r['mean_nodes']:.0f}; "
                              f"{1e3 * r['total_time_s'] / r['tasks']:.2f} ms)")
            tot["agp"] += a["total_time_s"]
            tot["rrt"] += r["total_time_s"]
            tot["agp_c"] += a["mean_collision_checks"]
            tot["rrt_c"] += r["mean_collision_checks"]
            tot["ok"] += a["solved"]
            tot["n"] += a["tasks"]
        cells.append(f"{tot['agp'] / tot['rrt']:.2f} ({tot['agp_c'] / tot['rrt_c']:.2f}; "
                     f"{100 * tot['ok'] / tot['n']:.1f} %)")
        rows.append(f"| {s} | " + " | ".join(cells) + " |")
        hard.append(f"| {s} | " + " | ".join(hard_cells) + f" | {tot['rrt_c'] / len(SEEDS):.0f} |")
    note = (f"\n{TASKS} tasks per sequence, 5 s limit, AGP and RRT-Connect in the same run. Each "
            "cell: AGP total time / RRT-Connect total time (AGP checks per task / RRT-Connect's; "
            "tasks solved by AGP / by RRT-Connect; AGP's p99 per task). Last column: the sums "
            "over the seeds (time, checks) and AGP's success rate.\n\n")
    hard_note = ("\n\nThe same runs, plain RRT-Connect's work per task (how hard each sequence "
                 "is; the planning block gives seed 1): mean collision checks per task (mean tree "
                 "nodes per task; mean time per task). Last column: the mean of the seeds' "
                 "checks per task.\n\n")
    hard_head = [head[0].replace("all seeds", "mean"), head[1]]
    return (stamp(cmds[:1] + ["... one per scene and seed"]) + note + "\n".join(head + rows) +
            hard_note + "\n".join(hard_head + hard) + "\n")


REPLAY_SCENES = ["thesis_c", "thesis_d"]
REPLAY_TASKS = 2  # per scene: the longest of the seed-1 run
REPLAYS = int(os.environ.get("AGP_REPLAYS", "30"))
SEQUENCE_REPLAYS = int(os.environ.get("AGP_SEQUENCE_REPLAYS", "10"))


def replay_block():
    """The seed-1 sequences and their longest tasks replanned over many planner seeds (bench/
    task_replay.cpp): what a sequence costs in expectation over the planners' seeds, and how
    far one run's draw of a heavy-tailed task is from its typical cost."""
    cmds, parts = [], []
    for s in THESIS:
        cmd = [os.path.join(BIN, "task_replay"), "--scenario", f"scenarios/{s}.yaml", "--seed",
               "1", "--tasks", str(TASKS), "--replays", str(SEQUENCE_REPLAYS)]
        cmds.append(short(cmd))
        parts.append(run(cmd))
    for s in REPLAY_SCENES:
        d = os.path.join(OUT, s)  # the planning block's run
        if not os.path.exists(os.path.join(d, "tasks.csv")):
            dirs, c = bench_dirs([s], "rrtconnect,agp", tag="replay")
            d, cmds = dirs[0], cmds + c
        by = ours_by_planner(d)
        cost = {}
        for name in ("rrtconnect", "agp"):
            for t in by[name]:
                k = int(t["task"])
                cost[k] = max(cost.get(k, 0), int(t["search_collision_checks"]))
        longest = sorted(cost, key=lambda k: (-cost[k], k))[:REPLAY_TASKS]
        for k in longest:
            cmd = [os.path.join(BIN, "task_replay"), "--scenario", f"scenarios/{s}.yaml",
                   "--seed", "1", "--task", str(k), "--replays", str(REPLAYS)]
            cmds.append(short(cmd))
            parts.append(run(cmd))
    note = ("\nThe first tables: every task of the seed-1 sequence of each thesis scene planned "
            f"{SEQUENCE_REPLAYS} times by each planner, and the sums over the tasks of the "
            "benchmark's own draws (replay 0) and of each task's mean over the replays: what the "
            "sequence costs in expectation over the planners' seeds. Checks are the query's "
            "(`collision_checks`: search and post-processing); AGP's figures leave out attractor "
            "extraction and the insert in every replay, replay 0 included (the planning block "
            "gives their share). Then the longest tasks alone.\n\n"
            "Each table: one task of the planning block's seed-1 run (the scene's tasks with the "
            "most search checks by either planner), planned again with "
            f"{REPLAYS} planner seeds, the first being the one agp bench gave it (replay 0). AGP "
            "replays it with its database as it stood at that task, frozen. Search checks: "
            "`search_collision_checks`; AGP's times exclude attractor extraction and the insert "
            "(nothing is stored during the replays).\n\n")
    return stamp(cmds) + note + "\n".join(parts)


def trees_block():
    """Tree sizes per query (both trees, `nodes` of tasks.csv) of the planning and seeds blocks'
    runs: the sizes the nearest-neighbour structure serves (docs/planning.md)."""
    rows = ["| scene | planner | runs | tasks | median | p90 | p99 | max |",
            "|---|---|---:|---:|---:|---:|---:|---:|"]
    shas = set()
    for s in THESIS + ["unstructured"]:
        dirs = [os.path.join(OUT, s)] + [os.path.join(OUT, f"seed{k}_{s}") for k in SEEDS]
        dirs = [d for d in dirs if os.path.exists(os.path.join(d, "tasks.csv"))]
        for d in dirs:
            with open(os.path.join(d, "summary.json")) as f:
                shas.add(json.load(f)["git_sha"][:12])
        for planner in ("rrtconnect", "agp"):
            nodes = []
            for d in dirs:
                with open(os.path.join(d, "tasks.csv")) as f:
                    nodes += [int(r["nodes"]) for r in csv.DictReader(f)
                              if r["planner"] == planner]
            if not nodes:
                continue
            nodes.sort()
            q = lambda x: nodes[min(len(nodes) - 1, int(x * len(nodes)))]
            rows.append(f"| {s} | {planner} | {len(dirs)} | {len(nodes)} | {q(0.5)} | {q(0.9)} "
                        f"| {q(0.99)} | {nodes[-1]} |")
    return (f"Computed {datetime.date.today().isoformat()} from the tasks.csv of the planning "
            f"block's seed-1 runs and the seeds block's runs in `build/benchmarks/` (written by "
            f"git {', '.join(sorted(shas))}): tree nodes per query, both trees.\n\n" +
            "\n".join(rows) + "\n")


def load_gbench(binary):
    path = os.path.join(OUT, binary + ".json")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        data = json.load(f)
    return {b.get("run_name", b["name"]): b for b in data["benchmarks"]
            if b.get("aggregate_name", "median") == "median"}


def load_summary(name):
    path = os.path.join(OUT, name, "summary.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        run = json.load(f)
    return {p["planner"]: p for p in run["planners"]}


def targets_block():
    """The targets of the issues against the figures of the other blocks (their raw outputs)."""
    rows = ["| target | measured | met |", "|---|---|---|"]

    def add(what, value, ok):
        rows.append(f"| {what} | {value} | {'yes' if ok else '**no**'} |")

    col = load_gbench("collision_bench")
    for robot, target in (("panda", 10e6), ("humanoid", 2e6)):
        for kind in ("config_check", "config_check_batch"):
            b = col.get(f"{kind}/{robot}_mixed")
            if b and "items_per_second" in b:
                add(f"{robot} configuration checks/s >= {si(target)} (`{kind}/{robot}_mixed`)",
                    si(b["items_per_second"]), b["items_per_second"] >= target)
    moc = load_gbench("mocap_bench")
    for name, b in sorted(moc.items()):
        if name.startswith("BM_Segment") and "items_per_second" in b:
            add(f"segmentation frames/s >= 1 M (`{name}`)", si(b["items_per_second"]),
                b["items_per_second"] >= 1e6)
    tdb = load_gbench("task_database_bench")
    for name, b in sorted(tdb.items()):
        if name.startswith("BM_Pick/") and name.endswith("/100000"):
            us = b["cpu_time"] * {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b["time_unit"]]
            add(f"pick in a 10^5-task database <= 100 us (`{name}` {b.get('label', '')})",
                f"{us:.0f} us", us <= 100)
    for name, b in sorted(tdb.items()):  # what AgpPlanner runs with the scenes' settings
        if name.startswith("BM_PickAgp/") and "/100000/" in name:
            us = b["cpu_time"] * {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b["time_unit"]]
            add(f"AGP's pick of a scene's examples in a 10^5-task database <= 100 us (`{name}` "
                f"{b.get('label', '')})", f"{us:.0f} us", us <= 100)
    for s in THESIS:
        p = load_summary(s)
        if not p or "agp" not in p or "rrtconnect" not in p:
            continue
        agp, rrt = p["agp"], p["rrtconnect"]
        add(f"{s}: AGP / RRT-Connect total time <= 0.5",
            f"{agp['total_time_s'] / rrt['total_time_s']:.2f}",
            agp["total_time_s"] <= 0.5 * rrt["total_time_s"])
        add(f"{s}: AGP success 100 %", f"{100 * agp['success_rate']:.1f} %",
            agp["success_rate"] == 1.0)
        add(f"{s}: AGP median <= 1 ms, p99 <= 16.7 ms",
            f"{agp['median_ms']:.2f} / {agp['p99_ms']:.2f} ms",
            agp["median_ms"] <= 1.0 and agp["p99_ms"] <= 16.7)
        if "ompl-rrtconnect" in p:
            o = p["ompl-rrtconnect"]
            add(f"{s}: RRT-Connect / OMPL RRTConnect total time <= 0.5",
                f"{rrt['total_time_s'] / o['total_time_s']:.2f}",
                rrt["total_time_s"] <= 0.5 * o["total_time_s"])
        peers = [p[k]["total_time_s"] for k in ("ompl-lightning", "ompl-thunder") if k in p]
        if peers:
            add(f"{s}: AGP / best of Lightning, Thunder <= 0.2",
                f"{agp['total_time_s'] / min(peers):.2f}",
                agp["total_time_s"] <= 0.2 * min(peers))
    for s in THESIS:  # the other task sequences of the seeds block, summed
        runs = [load_summary(f"seed{k}_{s}") for k in SEEDS]
        runs = [p for p in runs if p and "agp" in p and "rrtconnect" in p]
        if not runs:
            continue
        agp = sum(p["agp"]["total_time_s"] for p in runs)
        rrt = sum(p["rrtconnect"]["total_time_s"] for p in runs)
        seeds = ", ".join(str(k) for k in SEEDS)
        add(f"{s}, seeds {seeds} summed: AGP / RRT-Connect total time <= 0.5", f"{agp / rrt:.2f}",
            agp <= 0.5 * rrt)
        solved = sum(p["agp"]["solved"] for p in runs)
        tasks = sum(p["agp"]["tasks"] for p in runs)
        add(f"{s}, seeds {seeds}: AGP success 100 %", f"{100 * solved / tasks:.1f} %",
            solved == tasks)
        med = max(p["agp"]["median_ms"] for p in runs)
        p99 = max(p["agp"]["p99_ms"] for p in runs)
        add(f"{s}, seeds {seeds}, each: AGP median <= 1 ms, p99 <= 16.7 ms (the largest)",
            f"{med:.2f} / {p99:.2f} ms", med <= 1.0 and p99 <= 16.7)
    u = load_summary("unstructured")
    if u and "agp" in u and "rrtconnect" in u:
        r = u["agp"]["total_time_s"] / u["rrtconnect"]["total_time_s"]
        c = u["agp"]["mean_collision_checks"] / u["rrtconnect"]["mean_collision_checks"]
        add("unstructured: AGP / RRT-Connect total time <= 1.1 (checks ratio beside it)",
            f"{r:.2f} (checks {c:.2f})", r <= 1.1)
    missed = [r.split(" | ")[0].lstrip("| ") for r in rows[2:] if r.endswith("**no** |")]
    summary = ("Missed: " + "; ".join(missed) + "." if missed else "Every target above is met.")
    return (f"Computed {datetime.date.today().isoformat()} from the raw outputs in "
            f"`build/benchmarks/` written by the other blocks.\n\n" + "\n".join(rows) +
            "\n\n" + summary + "\n")


BLOCKS = {
    "collision": lambda: gbench_block("collision_bench"),
    "kinematics": lambda: gbench_block("kinematics_bench"),
    "mocap": lambda: gbench_block("mocap_bench"),
    "taskdb": lambda: gbench_block("task_database_bench"),
    "nn": lambda: gbench_block("nearest_neighbors_bench"),
    "planning": planning_block,
    "sensitivity": sensitivity_block,
    "threshold": threshold_block,
    "blocked": blocked_block,
    "seeds": seeds_block,
    "replay": replay_block,  # after planning: replays the longest tasks of its runs
    "smoothing": smoothing_block,
    "trees": trees_block,  # reads the planning and seeds blocks' outputs
    "targets": targets_block,  # last: reads the outputs of the others
}


def replace_block(text, name, body):
    pattern = re.compile(rf"(<!-- generated: {name} -->\n).*?(<!-- end: {name} -->)", re.S)
    if not pattern.search(text):
        sys.exit(f"update_benchmarks: docs/benchmarks.md has no block '{name}' "
                 f"(<!-- generated: {name} --> ... <!-- end: {name} -->)")
    return pattern.sub(lambda m: m.group(1) + body + m.group(2), text)


def main():
    names = sys.argv[1:] or list(BLOCKS)
    for n in names:
        if n not in BLOCKS:
            sys.exit(f"update_benchmarks: unknown block '{n}'; known: {' '.join(BLOCKS)}")
    # docs/benchmarks.md is written once, at the end: while the blocks run the checkout stays
    # as committed, so the git describe they record is not marked -dirty by this very file.
    # Each body is kept in build/benchmarks/blocks/ as it is done (a long run keeps progress).
    os.makedirs(os.path.join(OUT, "blocks"), exist_ok=True)
    bodies = {}
    for n in names:
        bodies[n] = BLOCKS[n]()
        with open(os.path.join(OUT, "blocks", n + ".md"), "w") as f:
            f.write(bodies[n])
        print(f"update_benchmarks: block '{n}' done", file=sys.stderr)
    with open(DOC) as f:
        text = f.read()
    for n in names:
        text = replace_block(text, n, bodies[n])
    with open(DOC, "w") as f:
        f.write(text)
    print(f"update_benchmarks: {', '.join(names)} written to docs/benchmarks.md", file=sys.stderr)


if __name__ == "__main__":
    main()
