"""Runs a study's cases over worker processes (joblib loky, or a Dask cluster) into the case store.

The runner knows nothing of the physics: a case is a dict of parameter overrides handed to the
public API. Exceptions inside a case are caught in the worker and come back as failed records.
"""
from __future__ import annotations

import hashlib
import json
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

from .. import __version__
from ..core.errors import InputError, Problem, SimulationError
from .metrics import check_metric_targets, compute_metrics
from .sampling import cases as make_cases
from .spec import Study
from .store import CaseStore


@dataclass
class SweepOutcome:
    total: int
    skipped: int
    ran: int
    failed: int
    resumed: bool
    wall_s: float
    store_path: Path
    failures: list = field(default_factory=list)


def case_key(base_digest: str, overrides: dict, versions: list) -> str:
    doc = {"base": base_digest, "overrides": overrides, "versions": versions}
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:32]


def run_case(params, case_id: int, key: str, overrides: dict, metrics, timeout_s=None) -> dict:
    """Worker side: simulate one case and reduce it to metrics; never raises."""
    import ttt_cli
    t0 = time.perf_counter()
    rec = {"key": key, "case_id": case_id, "overrides": overrides}
    try:
        p = params.with_overrides(overrides)

        def watchdog(t, t_end):
            if timeout_s is not None and time.perf_counter() - t0 > timeout_s:
                raise SimulationError(f"case timed out after {timeout_s:g} s of wall time (at t = {t:.0f} s)")

        result = ttt_cli.simulate(p, progress=watchdog if timeout_s else None)
        rec.update(status="ok", metrics=compute_metrics(result, metrics),
                   limits={f"{r.channel}.{r.bound}": bool(r.passed) for r in result.limits})
    except BaseException as exc:  # noqa: BLE001 - a case must never take the sweep down
        if isinstance(exc, KeyboardInterrupt):
            raise
        rec.update(status="failed", error=f"{type(exc).__name__}: {exc}", traceback=traceback.format_exc())
    rec["wall_s"] = time.perf_counter() - t0
    rec["peak_rss_mb"] = peak_rss_mb()
    return rec


def peak_rss_mb() -> float | None:
    """This process's peak resident memory so far (MB), or None where the OS does not say.

    Linux: ``VmHWM`` of /proc/self/status, the high-water mark of this process's own address space.
    (``getrusage``'s ``ru_maxrss`` survives ``exec``, so a loky worker would report at least the RSS
    its parent had when it was spawned.) Elsewhere ``ru_maxrss``.
    """
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024.0      # kB
    except (OSError, ValueError, IndexError):
        pass
    try:
        import resource
    except ImportError:          # Windows
        return None
    kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return kb / (1 << 20) if sys.platform == "darwin" else kb / 1024.0   # macOS reports bytes


def prepare(study: Study):
    """Load the base parameters and every case's overrides, validated in the parent (all problems at once)."""
    import ttt_cli
    from ..core.channels import all_channels
    base = ttt_cli.load_params(study.params_path, plugins=study.plugins)
    problems = []
    case_list = make_cases(study)
    seen = set()
    for ov in case_list:
        try:
            base.with_overrides(ov)
        except InputError as exc:
            for p in exc.problems:
                if (p.key, p.message) not in seen:
                    seen.add((p.key, p.message))
                    problems.append(Problem(p.message, file=study.source, key=f"parameters.{p.key}"))
    chans = all_channels()
    names = {c.name("us") for c in chans.values()} | {c.name("si") for c in chans.values()}
    limit_channels = set(base.table("Limits")["channel"])
    problems += [Problem(m, file=study.source, key="metrics") for m in
                 check_metric_targets(study.metrics, names, limit_channels)]
    if problems:
        raise InputError(problems, "invalid study")
    return base, case_list


def warm_worker(plugin_paths: tuple[str, ...] = ()) -> dict:
    """Worker side, before any case: import ttt, load the plugins and the compiled kernels, so the
    first real case does not pay for them (runs while the parent is still loading the study)."""
    import numpy as np
    import ttt_cli
    from ..core.defaults import default_schema
    from ..core.params import params_from_defaults
    p = params_from_defaults(default_schema())   # no workbook to read: the point is the imports and kernels
    p.plugin_paths = tuple(plugin_paths)
    m = ttt_cli.api.build_model(p)
    y = m.initial_state()
    m.rhs(0.0, y)
    m.evaluate(np.array([0.0, 1.0]), np.repeat(y[:, None], 2, axis=1))
    return {"warmup": True}


def run_study(study: Study, out_dir: Path, *, workers: int | None = None, backend: str = "loky",
              scheduler: str | None = None, restart: bool = False, retry_failed: bool = False,
              fail_fast: bool = False, progress=None) -> SweepOutcome:
    """Run (or resume) a study; every finished case is stored as it arrives.

    With the loky backend the workers are started and warmed up first, and the parent loads and
    validates the study while they do: the job list is a generator that joblib consumes lazily.
    """
    from joblib import Parallel, delayed, parallel_config
    wall0 = time.perf_counter()
    out_dir = Path(out_dir)
    state: dict = {}

    def case_jobs():
        base, case_list = prepare(study)                     # InputError here: nothing stored
        store, todo, outcome = _open_store(study, base, case_list, out_dir, restart, retry_failed)
        state.update(store=store, outcome=outcome)
        if progress:
            progress("start", outcome)
        for i, k, ov in todo:
            yield delayed(run_case)(base, i, k, ov, study.metrics, study.case_timeout_s)

    n_jobs = workers or study.workers
    try:
        if backend == "dask":
            jobs = list(case_jobs())
            if jobs:
                from distributed import Client
                client = Client(scheduler) if scheduler else Client(processes=True, n_workers=n_jobs,
                                                                    threads_per_worker=1)
                try:
                    with parallel_config(backend="dask"):
                        _drain(Parallel(n_jobs=-1, return_as="generator_unordered")(jobs), state, fail_fast,
                               progress)
                finally:
                    client.close()
        else:
            def all_jobs():
                if n_jobs > 1:
                    for _ in range(n_jobs):
                        yield delayed(warm_worker)(tuple(study.plugins))
                yield from case_jobs()
            _drain(Parallel(n_jobs=n_jobs, backend=backend, return_as="generator_unordered",
                            pre_dispatch="2*n_jobs")(all_jobs()), state, fail_fast, progress)
        outcome, store = state["outcome"], state["store"]
        outcome.wall_s = time.perf_counter() - wall0
        outcome.failures = [r for r in store.records() if r["status"] == "failed"]
        outcome.failed = len(outcome.failures)
        return outcome
    finally:
        if "store" in state:
            state["store"].close()


def _open_store(study, base, case_list, out_dir, restart, retry_failed):
    import ttt_cli
    store_path = out_dir / "cases.sqlite"
    if restart and store_path.exists():
        store_path.unlink()
    store = CaseStore(store_path)
    stored = store.get_setting("settings")
    if stored is not None and stored != json.loads(json.dumps(study.settings())):
        store.close()
        raise InputError([Problem("the study's sampling settings differ from those stored in "
                                  f"{store_path}; use --restart to start over", file=study.source)],
                         "study changed")
    store.set_setting("settings", study.settings())
    store.set_setting("study", {"name": study.name, "source": study.source, "ttt_version": __version__,
                                "metrics": [m.name for m in study.metrics],
                                "params": base.source, "params_sha256": base.file_sha256})
    versions = [(r["name"], r["version"]) for r in ttt_cli.api.plugin_set(base.plugin_paths).describe()]
    digest = base.digest()
    keyed = [(i, case_key(digest, ov, versions), ov) for i, ov in enumerate(case_list)]
    status = store.status()
    todo = [(i, k, ov) for i, k, ov in keyed
            if status.get(k) is None or (retry_failed and status.get(k) == "failed")]
    skipped = len(keyed) - len(todo)
    return store, todo, SweepOutcome(len(keyed), skipped, 0, 0, skipped > 0, 0.0, store_path)


def _drain(results, state: dict, fail_fast: bool, progress) -> None:
    for rec in results:
        if rec.get("warmup"):
            continue
        state["store"].put(rec)
        outcome = state["outcome"]
        outcome.ran += 1
        if rec["status"] != "ok":
            outcome.failed += 1
        if progress:
            progress("case", outcome, rec)
        if fail_fast and rec["status"] != "ok":
            break
