"""Wall time of the default mission and the cost of one right-hand-side call.

    python benchmarks/mission_benchmark.py               # table
    python benchmarks/mission_benchmark.py --breakdown   # plus time per subsystem in one RHS call
    python benchmarks/mission_benchmark.py --params my.xlsx --plugin my_models.py --no-cold --breakdown
                                                         # your own aircraft and plugin models

Rows:
- cold process: a fresh interpreter with an empty numba cache (``NUMBA_CACHE_DIR`` set to a new
  temporary directory), so every kernel is compiled: what the first run on a new machine / in CI costs;
- warm process: a fresh interpreter reusing that cache (kernels loaded, not compiled);
- warm in-process: ``simulate`` again in one interpreter (kernels already loaded), median of 7 runs
  (min and max beside it): the cost of a mission in a sweep worker;
- generic path: the same, with the whole-aircraft kernel switched off, i.e. what a run with any plugin
  model costs (every subsystem through Python and numpy, the path all models had before the fused
  kernel), median of 3.
Each process row gives the time of ``import ttt_cli`` + ``load_params`` + ``simulate`` and of
``simulate`` alone.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

_CHILD = r"""
import json, sys, time
t0 = time.perf_counter()
import ttt_cli
args = json.loads(sys.argv[1])
p = ttt_cli.load_params(args["params"], plugins=args["plugins"])
t1 = time.perf_counter()
r = ttt_cli.simulate(p)
t2 = time.perf_counter()
print(json.dumps({"total": t2 - t0, "simulate": t2 - t1, "solver": r.metadata["solver"],
                  "settle": r.metadata["settle_solver"],
                  "closure": r.metadata["energy_ledger"]["closure_error"]}))
"""


def _child(cache_dir: str | None, params: str | None, plugins: list[str]) -> dict:
    """One fresh interpreter; ``cache_dir`` None = the package's own kernel cache."""
    env = dict(os.environ) if cache_dir is None else dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
    out = subprocess.run([sys.executable, "-c", _CHILD, json.dumps({"params": params, "plugins": plugins})],
                         env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _rhs_cost(model, t, y, k, repeat=2000) -> float:
    import numpy as np
    Y = y if k == 1 else np.repeat(y[:, None], k, axis=1)
    model.rhs(t, Y)
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(repeat // 5):
            model.rhs(t, Y)
        best = min(best, (time.perf_counter() - t0) / (repeat // 5))
    return best


def _breakdown(model, t, y) -> list[tuple[str, float]]:
    """Time per subsystem phase inside one generic evaluate() at state y (k = 1)."""
    import numpy as np
    rows = {}
    n = 500
    for _ in range(n):
        bus = {"hx_in": {}, "hx_out": {}, "ledger": {}, "hx_out_count": model._hx_counts,
               "lca_setpoint": model._lca_setpoint}
        xs = [y[model.slices[s.name]] for s in model.subsystems]
        for s, x in zip(reversed(model.subsystems), reversed(xs)):
            t0 = time.perf_counter()
            s.publish(x, bus)
            rows[s.name] = rows.get(s.name, 0.0) + time.perf_counter() - t0
        dy = np.empty_like(y)
        for s, x in zip(model.subsystems, xs):
            t0 = time.perf_counter()
            dy[model.slices[s.name]] = s.derivatives(t, x, bus)
            rows[s.name] = rows.get(s.name, 0.0) + time.perf_counter() - t0
    return [(k, v / n) for k, v in rows.items()]


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--breakdown", action="store_true", help="time per subsystem in one RHS call")
    ap.add_argument("--no-cold", action="store_true", help="skip the cold (compiling) process")
    ap.add_argument("--params", default=None, help="a parameter workbook (default: the bundled aircraft)")
    ap.add_argument("--plugin", action="append", default=[], help="a plugin file the workbook's models need")
    args = ap.parse_args(argv)
    plugins = [str(Path(x).resolve()) for x in args.plugin]

    import numpy as np
    rows = []
    with tempfile.TemporaryDirectory(prefix="ttt-numba-") as cache:
        if not args.no_cold:
            rows.append(("cold process (compiles kernels)", _child(cache, args.params, plugins)))
        # after a cold row, its fresh cache; else the package's (compiled by any earlier run)
        rows.append(("warm process (kernel cache)", _child(None if args.no_cold else cache, args.params, plugins)))

    import ttt_cli
    from ttt_cli.core import fastrhs
    from ttt_cli.api import build_model
    p = ttt_cli.load_params(args.params, plugins=plugins)
    ttt_cli.simulate(p)

    def timed(n):
        walls, res = [], None
        for _ in range(n):
            t0 = time.perf_counter()
            res = ttt_cli.simulate(p)
            walls.append(time.perf_counter() - t0)
        return statistics.median(walls), min(walls), max(walls), res

    med, lo, hi, r = timed(7)
    rows.append(("warm in-process (median of 7)", {"total": None, "simulate": med, "range": (lo, hi),
                                                     "solver": r.metadata["solver"],
                                                     "settle": r.metadata["settle_solver"],
                                                     "closure": r.metadata["energy_ledger"]["closure_error"]}))
    build = fastrhs.FusedRHS.build
    fastrhs.FusedRHS.build = classmethod(lambda cls, model: None)
    try:
        gmed, glo, ghi, g = timed(3)
    finally:
        fastrhs.FusedRHS.build = build
    rows.append(("generic path (plugin models)", {"total": None, "simulate": gmed, "range": (glo, ghi),
                                                  "solver": g.metadata["solver"],
                                                  "settle": g.metadata["settle_solver"],
                                                  "closure": g.metadata["energy_ledger"]["closure_error"]}))
    same = all(np.array_equal(r.columns[k], g.columns[k]) for k in r.columns)

    print(f"machine: {platform.platform()}, {platform.processor() or platform.machine()}, "
          f"cpu_count={os.cpu_count()}, python {platform.python_version()}")
    hdr = f"{'run':34s} {'total s':>8s} {'simulate s':>10s} {'steps':>6s} {'RHS':>6s} {'Jac':>5s} {'LU':>5s} {'closure':>10s}"
    print(hdr)
    print("-" * len(hdr))
    for name, d in rows:
        s, st = d["solver"], d["settle"] or {}
        tot = "" if d["total"] is None else f"{d['total']:.2f}"
        steps = s["n_steps"] + st.get("n_steps", 0)
        rhs = s["n_rhs_evals"] + st.get("n_rhs_evals", 0)
        jac = s["n_jac_evals"] + st.get("n_jac_evals", 0)
        lu = s["n_lu_decomps"] + st.get("n_lu_decomps", 0)
        rng = f"  ({d['range'][0]:.2f}-{d['range'][1]:.2f})" if "range" in d else ""
        print(f"{name:34s} {tot:>8s} {d['simulate']:10.2f} {steps:6d} {rhs:6d} {jac:5d} {lu:5d} {d['closure']:10.2e}"
              f"{rng}")
    print("(steps/RHS/Jac/LU: mission + settle pre-run)")
    print(f"fused and generic paths give {'bit-identical' if same else 'DIFFERENT'} time series")

    model = build_model(p)
    i = len(r.timeseries) // 3
    ts = r.timeseries["time_s"].to_numpy()
    # a mid-mission state: rerun the mission's trajectory is not stored, so integrate to there cheaply
    from ttt_cli.solver import integrate
    scales = np.array([s_.scale for s_ in model.state_specs])
    y0, _ = model._settled_initial_state(scales)
    _, Y, _ = integrate(model.rhs, y0, float(ts[i]), scales, model.settings)
    y = Y[:, -1].copy()
    c1 = _rhs_cost(model, float(ts[i]), y, 1)
    c9 = _rhs_cost(model, float(ts[i]), y, 9)
    path = "fused kernel" if model._fused else "generic path: a model is not a built-in"
    print(f"one RHS call at t = {ts[i]:.0f} s ({path}; what the solver calls): k=1 {c1 * 1e6:.0f} us, "
          f"k=9 {c9 * 1e6:.0f} us")

    class _Generic:  # the subsystem-by-subsystem path (plugin models, output sampling)
        def rhs(self, t, y):
            return model.evaluate(t, y)[0]
    g1 = _rhs_cost(_Generic(), float(ts[i]), y, 1, repeat=500)
    print(f"one generic evaluate() at the same state: k=1 {g1 * 1e6:.0f} us")
    if args.breakdown:
        for name, sec in sorted(_breakdown(model, float(ts[i]), y), key=lambda kv: -kv[1]):
            print(f"  {name:14s} {sec * 1e6:7.1f} us")


if __name__ == "__main__":
    main()
