"""Wall time of a sweep on 1 and 2 workers, the runner's overhead, and the two example studies.

    python benchmarks/sweep_benchmark.py                 # everything (about 3 min on 2 cores)
    python benchmarks/sweep_benchmark.py --no-examples   # only the grids on 1 and 2 workers
    python benchmarks/sweep_benchmark.py --repeat 3      # best of 3 for the grid rows (noisy machine)
    python benchmarks/sweep_benchmark.py --sizes 16      # only the 16-case grid

Rows:
- ``run_study, N cases, W worker(s)``: N cases of the default 2-hour mission (default parameters but a
  4 x N/4 grid over ``pao.reservoir_mass`` and ``fuel.initial_mass``) through
  :func:`ttt_cli.study.runner.run_study`, each configuration in a fresh interpreter (so no warm kernels
  or reused workers carry over from the previous row) into a fresh output folder with
  ``restart=True``. ``wall`` is run_study's own time (load + validate the parameters, run every case,
  store them); the cases run in 1 or 2 worker processes of the sweep's own pool.
- ``ttt sweep studies/<name>.toml``: the example studies through the command line (subprocess,
  ``--out`` into a fresh temporary folder, ``--restart``); ``wall`` is the whole command (interpreter,
  imports, cases, tables and plots), ``sweep`` the runner's time as the command reports it.

Columns: cases/min = cases / wall; mean case = mean simulate time per case (``wall_s`` stored with
each case, measured in the worker); overhead = (wall x workers / cases - mean case) / mean case: the
time per case that is not simulation (start-up, pickling, scheduling, the store, idle workers at the
end); peak RSS = the largest resident memory any worker reached (recorded with each case).
Below the table: the per-case overhead at the margin, from two study sizes N1 < N2 on the same
workers, (wall(N2) - wall(N1)) x workers / (N2 - N1) against the mean case: the runner's cost per
case once the workers are up (pickling, scheduling, storing); and the Amdahl ceiling of the
speed-up, (S + N c) / (S + N c / 2) with S the serial part of the 1-worker run (setup + the first
case's extra time loading kernels) and c the median case: what perfect workers that cost nothing
to start would give. The first case in each worker process also loads the numba kernels (from
``ttt_cli/core/__pycache__`` when cached, else it compiles them), so it is slower than the rest.
``other load`` is the CPU (in cores) that other processes used while a row ran: on a shared machine
the speed-up is only meaningful when it is near 0 for both grid rows.
Targets: speed-up (1 -> 2 workers) >= 1.8x, overhead <= 5 %.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import re
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAO_LEVELS = [40.0, 60.0, 80.0, 100.0]                # lb (default 60)
FUEL_RANGE = (50000.0, 80000.0)                        # lb (default 90,000)


def grid(n_cases: int) -> dict:
    """4 PAO masses x n_cases/4 fuel masses (16 cases: 50, 60, 70, 80 klb)."""
    n_fuel = max(1, n_cases // len(PAO_LEVELS))
    fuel = [float(v) for v in (FUEL_RANGE[0] + (FUEL_RANGE[1] - FUEL_RANGE[0]) * k / max(n_fuel - 1, 1)
                               for k in range(n_fuel))]
    return {"pao.reservoir_mass": PAO_LEVELS, "fuel.initial_mass": fuel}

METRICS = ["max:lca_supply_temp_degF", "time_outside:lca_supply_temp", "margin:lca_supply_temp", "passed"]
TARGET_SPEEDUP = 1.8
TARGET_OVERHEAD_PCT = 5.0


def _case_stats(store: Path) -> dict:
    db = sqlite3.connect(store)
    try:
        rows = db.execute("SELECT status, wall_s, peak_rss_mb FROM cases ORDER BY finished_at").fetchall()
    finally:
        db.close()
    walls = [w for _, w, _ in rows if w is not None]
    rss = [m for _, _, m in rows if m is not None]
    return {"cases": len(rows), "failed": sum(s != "ok" for s, _, _ in rows),
            "peak_rss_mb": max(rss) if rss else float("nan"),
            "mean_case_s": statistics.fmean(walls) if walls else float("nan"),
            "median_case_s": statistics.median(walls) if walls else float("nan"),
            "max_case_s": max(walls) if walls else float("nan")}


def _gaps(spans: list) -> dict:
    by_pid: dict = {}
    for pid, start, end in spans:
        by_pid.setdefault(pid, []).append((start, end))
    gaps = []
    for runs in by_pid.values():
        runs.sort()
        gaps += [b[0] - a[1] for a, b in zip(runs, runs[1:])]
    return {"mean_gap_ms": 1e3 * statistics.fmean(gaps) if gaps else float("nan"),
            "max_gap_ms": 1e3 * max(gaps) if gaps else float("nan")}


def child(workers: int, n_cases: int, out: Path) -> None:
    """In a fresh interpreter: run the grid of ``n_cases`` with ``workers``; print its numbers as JSON."""
    from ttt_cli.study.runner import run_study
    from ttt_cli.study.spec import parse_study
    spans = []
    study = parse_study({"name": "sweep_benchmark", "method": "grid", "workers": workers, "metrics": METRICS,
                         "parameters": {k: {"levels": v} for k, v in grid(n_cases).items()}})
    marks = {}

    def progress(kind, outcome, rec=None):
        now = time.perf_counter()
        if kind == "start":
            marks["setup_s"] = now - t0
        else:
            if "span" in rec:               # (worker pid, start, end); absent for a killed worker
                spans.append(rec["span"])
            if "first_s" not in marks:
                marks["first_s"] = now - t0
                marks["first_case_s"] = rec["wall_s"]

    t0 = time.perf_counter()
    outcome = run_study(study, out, workers=workers, restart=True, progress=progress)
    wall = time.perf_counter() - t0
    stats = _case_stats(outcome.store_path)
    print(json.dumps({"wall_s": wall, "runner_wall_s": outcome.wall_s, "ran": outcome.ran, **marks, **stats,
                      **_gaps(spans)}))


_CONCURRENT = r"""
import sys, time, ttt_cli
p = ttt_cli.load_params()
ttt_cli.simulate(p)
t = time.perf_counter()
for _ in range(int(sys.argv[1])):
    ttt_cli.simulate(p)
print((time.perf_counter() - t) / int(sys.argv[1]))
"""


def machine_scaling(n: int = 8) -> tuple[float, float]:
    """Mean simulate time of the default mission in one process alone, and in two processes at once
    (no runner at all): how much two simultaneous missions slow each other on this machine."""
    cmd = [sys.executable, "-c", _CONCURRENT, str(n)]
    alone = float(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True) for _ in range(2)]
    pair = [float(pr.communicate()[0]) for pr in procs]
    return alone, statistics.fmean(pair)


def _machine_busy_s() -> float:
    """CPU seconds spent by every process on the machine so far (user + nice + system), or NaN."""
    try:
        with open("/proc/stat") as f:
            v = [int(x) for x in f.readline().split()[1:4]]
        return sum(v) / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError):
        return float("nan")


def _measured(cmd: list[str]) -> tuple[subprocess.CompletedProcess, float, float]:
    """Run ``cmd``; returns (result, wall s, other load in cores: CPU used on the machine meanwhile by
    anything but ``cmd`` and its workers, which are reaped by it and so counted in our children's times)."""
    b0, c0, t0 = _machine_busy_s(), os.times(), time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    b1, c1, t1 = _machine_busy_s(), os.times(), time.perf_counter()
    own = (c1.children_user + c1.children_system) - (c0.children_user + c0.children_system)
    return r, t1 - t0, max(0.0, ((b1 - b0) - own) / (t1 - t0))


def _run_child(workers: int, n_cases: int, out: Path) -> dict:
    r, _, other = _measured([sys.executable, __file__, "--child", str(workers), "--cases", str(n_cases),
                             "--out", str(out)])
    if r.returncode != 0:
        raise SystemExit(f"benchmark child ({workers} workers) failed:\n{r.stdout}\n{r.stderr}")
    return dict(json.loads(r.stdout.strip().splitlines()[-1]), other_load=other)


def _run_example(toml: Path, out: Path) -> dict:
    r, wall, other = _measured([sys.executable, "-m", "ttt_cli.cli", "sweep", str(toml), "--out", str(out),
                                "--restart"])
    m = re.search(r"([\d.]+) s wall", r.stdout)
    from ttt_cli.study.spec import load_study
    workers = load_study(toml).workers
    stats = _case_stats(out / "cases.sqlite") if (out / "cases.sqlite").exists() else \
        {"cases": 0, "failed": 0, "mean_case_s": float("nan"), "median_case_s": float("nan"),
         "max_case_s": float("nan")}
    plots = sorted(p.name for p in out.glob("*.png"))
    return {"wall_s": wall, "sweep_s": float(m.group(1)) if m else float("nan"), "rc": r.returncode,
            "workers": workers, "plots": plots, "other_load": other, "stderr": r.stderr[-2000:] if r.returncode not in (0, 1) else "",
            **stats}


def _overhead_pct(wall: float, workers: int, cases: int, mean_case: float) -> float:
    return (wall * workers / cases - mean_case) / mean_case * 100.0


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--child", type=int, default=None, help=argparse.SUPPRESS)
    ap.add_argument("--out", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--cases", type=int, default=16, help=argparse.SUPPRESS)
    ap.add_argument("--sizes", default="16,64",
                    help="study sizes (cases, multiples of 4) to run on 1 and 2 workers; default 16,64")
    ap.add_argument("--no-examples", action="store_true", help="skip the example studies")
    ap.add_argument("--repeat", type=int, default=1,
                    help="run the 1- and 2-worker grid this many times (alternating) and keep the fastest of each")
    args = ap.parse_args(argv)
    if args.child is not None:
        child(args.child, args.cases, Path(args.out))
        return
    sizes = sorted({int(v) for v in args.sizes.split(",")})

    root = Path(tempfile.mkdtemp(prefix="ttt_sweep_bench_"))
    cache = ROOT / "ttt_cli" / "core" / "__pycache__"
    n_cached = len(list(cache.glob("*.nbi"))) if cache.is_dir() else 0
    print(f"machine: {platform.platform()}, {platform.processor() or platform.machine()}, "
          f"cpu_count={os.cpu_count()}, python {platform.python_version()}")
    print(f"numba kernel cache: {n_cached} kernel index files in {cache.relative_to(ROOT)}")
    print(f"outputs under {root}")
    print("grids: " + "; ".join(f"{n} cases = pao.reservoir_mass {PAO_LEVELS} lb x fuel.initial_mass "
                                f"{len(grid(n)['fuel.initial_mass'])} levels {FUEL_RANGE[0]:.0f}-{FUEL_RANGE[1]:.0f} lb"
                                for n in sizes))
    print()

    best: dict[tuple[int, int], dict] = {}
    for k in range(max(1, args.repeat)):
        for n in sizes:
            for w in (1, 2):
                d = _run_child(w, n, root / f"grid_{n}c_{w}w_{k + 1}")
                d["workers"] = w
                if args.repeat > 1:
                    print(f"  run {k + 1}, {n} cases, {w} worker(s): {d['wall_s']:.1f} s wall, mean case "
                          f"{d['mean_case_s']:.2f} s, other load {d['other_load']:.2f} cores")
                if (n, w) not in best or d["wall_s"] < best[(n, w)]["wall_s"]:
                    best[(n, w)] = d
    if args.repeat > 1:
        print(f"(fastest of {args.repeat} runs below)\n")

    hdr = (f"{'run':44s} {'cases':>5s} {'failed':>6s} {'wall s':>8s} {'speed-up':>8s} {'cases/min':>9s} "
           f"{'mean case s':>11s} {'median s':>8s} {'slowest s':>9s} {'overhead':>8s} {'peak RSS MB':>11s} "
           f"{'other load':>10s}")
    print(hdr)
    print("-" * len(hdr))

    def line(name, d, speedup, overhead_wall=None):
        ov = _overhead_pct(overhead_wall or d["wall_s"], d["workers"], d["cases"], d["mean_case_s"]) \
            if d["cases"] else float("nan")
        sp = f"{speedup:.2f}x" if speedup is not None else ""
        print(f"{name:44s} {d['cases']:5d} {d['failed']:6d} {d['wall_s']:8.1f} {sp:>8s} "
              f"{d['cases'] / d['wall_s'] * 60:9.1f} {d['mean_case_s']:11.2f} {d['median_case_s']:8.2f} "
              f"{d['max_case_s']:9.2f} {ov:7.1f}% {d['peak_rss_mb']:11.0f} {d['other_load']:10.2f}")
        return ov

    ovs = {}
    for n in sizes:
        for w in (1, 2):
            d = best[(n, w)]
            ovs[(n, w)] = line(f"run_study, {n} cases, {w} worker{'s' if w > 1 else ''}", d,
                               best[(n, 1)]["wall_s"] / d["wall_s"] if w > 1 else None)

    examples = []
    if not args.no_examples:
        for name in ("hx_mass", "descent_sobol"):
            d = _run_example(ROOT / "studies" / f"{name}.toml", root / name)
            examples.append((name, d))
            line(f"ttt sweep studies/{name}.toml ({d['workers']} w)", d, None, overhead_wall=d["sweep_s"])
    print()
    for n in sizes:
        one, two = best[(n, 1)], best[(n, 2)]
        speedup = one["wall_s"] / two["wall_s"]
        serial = one["setup_s"] + max(0.0, one["first_case_s"] - one["median_case_s"])
        c = one["median_case_s"]
        ceiling = (serial + n * c) / (serial + n * c / 2)
        print(f"{n} cases: speed-up 1 -> 2 workers {speedup:.2f}x (target >= {TARGET_SPEEDUP}x: "
              f"{'met' if speedup >= TARGET_SPEEDUP else 'NOT met'}); Amdahl ceiling {ceiling:.2f}x "
              f"(serial {serial:.2f} s: setup {one['setup_s']:.2f} s + first case's kernel loading "
              f"{serial - one['setup_s']:.2f} s; median case {c:.2f} s)")
        print(f"  overhead incl. start-up, 2 workers: {ovs[(n, 2)]:.1f} % (target <= {TARGET_OVERHEAD_PCT:g} %: "
              f"{'met' if ovs[(n, 2)] <= TARGET_OVERHEAD_PCT else 'NOT met'}); 1 worker: {ovs[(n, 1)]:.1f} %")
        for w in (1, 2):
            d = best[(n, w)]
            start = d["first_s"] - d["setup_s"] - d["first_case_s"]
            print(f"  {w} worker(s): setup (load + validate parameters, open the store) {d['setup_s']:.2f} s; "
                  f"first case back {d['first_s'] - d['setup_s']:.2f} s later, {d['first_case_s']:.2f} s of it "
                  f"simulating -> {start:.2f} s to start a worker and hand it the case")
        print(f"  between one worker's consecutive cases (2 workers): mean {two['mean_gap_ms']:.1f} ms, "
              f"max {two['max_gap_ms']:.1f} ms = {two['mean_gap_ms'] / 1e3 / two['mean_case_s'] * 100:.1f} % of a "
              f"case: the runner's own per-case cost in the workers (target <= {TARGET_OVERHEAD_PCT:g} %)")
    alone, pair = machine_scaling()
    print(f"machine: one default mission {alone:.3f} s alone, {pair:.3f} s with two running at once (no runner):"
          f" 2 processes give at most {2 * alone / pair:.2f}x here")
    for a, b in zip(sizes, sizes[1:]):
        for w in (1, 2):
            da, db = best[(a, w)], best[(b, w)]
            per_case = (db["wall_s"] - da["wall_s"]) * w / (b - a)
            mean = (da["mean_case_s"] * a + db["mean_case_s"] * b) / (a + b)
            marginal = (per_case - mean) / mean * 100.0
            print(f"per-case overhead at the margin ({a} -> {b} cases, {w} worker{'s' if w > 1 else ''}): "
                  f"{per_case:.3f} s of wall per case vs {mean:.3f} s simulating = {marginal:+.1f} %"
                  + (f" (target <= {TARGET_OVERHEAD_PCT:g} %: {'met' if marginal <= TARGET_OVERHEAD_PCT else 'NOT met'})"
                     if w == 2 else ""))
    for name, d in examples:
        note = {0: "ok", 1: "exit 1: some cases failed"}.get(d["rc"], f"exit {d['rc']}")
        print(f"ttt sweep {name}: {d['wall_s']:.1f} s for the command, {d['sweep_s']:.1f} s in the runner; "
              f"{note}; {len(d['plots'])} plots in {root / name}")
        if d["stderr"]:
            print(d["stderr"])
    print("(other load: CPU cores busy with other processes during the row, from /proc/stat; above ~0.1 the "
          "machine was shared and the row's times are inflated)")
    print("(wall: run_study rows = run_study alone; ttt sweep rows = the whole command incl. interpreter start,"
          " tables and plots, their overhead from the runner's own time)")


if __name__ == "__main__":
    main()
