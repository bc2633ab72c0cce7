"""Study analysis: case tables, pass rates, Sobol' indices with confidence intervals (SALib)."""
from __future__ import annotations

import numpy as np
import pandas as pd

from ..framework.errors import InputError, Problem
from .sampling import cases as make_cases
from .sampling import expected_rows, salib_problem
from .spec import Study


def cases_frame(records: list[dict]) -> pd.DataFrame:
    """One row per case: id, status, parameters, metrics, pass/fail per limit, error."""
    rows = []
    for r in records:
        row = {"case_id": r["case_id"], "status": r["status"]}
        row.update(r["overrides"])
        row.update(r["metrics"] or {})
        row.update({f"pass:{k}": v for k, v in (r["limits"] or {}).items()})
        row["warnings"] = len(r.get("warnings") or [])
        row["wall_s"] = r["wall_s"]
        row["peak_rss_mb"] = r.get("peak_rss_mb")
        row["error"] = r["error"] or ""
        rows.append(row)
    return pd.DataFrame(rows).sort_values("case_id").reset_index(drop=True) if rows else pd.DataFrame()


def pass_rates(records: list[dict]) -> pd.DataFrame:
    ok = [r for r in records if r["status"] == "ok"]
    keys = sorted({k for r in ok for k in (r["limits"] or {})})
    return pd.DataFrame([{"limit": k, "cases": len(ok), "passed": sum(r["limits"][k] for r in ok),
                          "pass_rate": (sum(r["limits"][k] for r in ok) / len(ok)) if ok else float("nan")}
                         for k in keys])


def sobol_indices(study: Study, records: list[dict], stored_settings: dict | None = None) -> pd.DataFrame:
    """S1, ST (and S2) with confidence intervals for every metric; refuses on incomplete data."""
    from SALib.analyze import sobol as sobol_analyze
    problems = []
    if stored_settings is not None and stored_settings != study.settings():
        problems.append(Problem("stored sampling settings (N, seed, second order, bounds) differ from the study "
                                "file: indices would be wrong", file=study.source))
    by_id = {r["case_id"]: r for r in records}
    n_rows = expected_rows(study)
    failed = [i for i, r in by_id.items() if r["status"] != "ok"]
    missing = [i for i in range(n_rows) if i not in by_id]
    if failed:
        problems.append(Problem(f"{len(failed)} case(s) failed (e.g. case {failed[0]}): rerun with --retry-failed "
                                "before analysing", file=study.source))
    if missing:
        problems.append(Problem(f"{len(missing)} of {n_rows} cases are missing: finish the sweep first",
                                file=study.source))
    expected = make_cases(study)
    if not problems and any(by_id[i]["overrides"] != expected[i] for i in range(n_rows)):
        problems.append(Problem("stored cases do not match the study's sample", file=study.source))
    if problems:
        raise InputError(problems, "cannot analyse the study")
    prob = salib_problem(study)
    out = []
    for m in study.metrics:
        y = np.array([by_id[i]["metrics"][m.name] for i in range(n_rows)], float)
        if not np.all(np.isfinite(y)):  # SALib silently returns zeros with one NaN
            raise InputError([Problem(f"metric {m.name!r} has non-finite values", file=study.source)],
                             "cannot analyse the study")
        if np.ptp(y) == 0:
            for name in prob["names"]:
                out.append({"metric": m.name, "parameter": name, "S1": 0.0, "S1_conf": 0.0, "ST": 0.0,
                            "ST_conf": 0.0, "note": "metric constant over the sample"})
            continue
        res = sobol_analyze.analyze(prob, y, calc_second_order=study.second_order, seed=study.seed)
        for j, name in enumerate(prob["names"]):
            out.append({"metric": m.name, "parameter": name, "S1": res["S1"][j], "S1_conf": res["S1_conf"][j],
                        "ST": res["ST"][j], "ST_conf": res["ST_conf"][j], "note": ""})
        if study.second_order:
            for a in range(len(prob["names"])):
                for b in range(a + 1, len(prob["names"])):
                    out.append({"metric": m.name, "parameter": f"{prob['names'][a]} x {prob['names'][b]}",
                                "S2": res["S2"][a, b], "S2_conf": res["S2_conf"][a, b], "note": "second order"})
    return pd.DataFrame(out)


MORRIS_RESAMPLES = 1000         # bootstrap resamples for the confidence interval of mu*
MORRIS_CONF_LEVEL = 0.95
MORRIS_COLUMNS = ["metric", "rank", "parameter", "mu_star", "mu_star_conf", "mu", "sigma", "sigma_over_mu_star",
                  "trajectories", "dropped", "note"]


def morris_indices(study: Study, records: list[dict],
                   stored_settings: dict | None = None) -> tuple[pd.DataFrame, list[str]]:
    """Morris elementary effects per metric and parameter: mu, mu* (mean of |EE|), sigma and the
    bootstrap confidence interval of mu*; returns (table, notes).

    An elementary effect needs both cases of its step, so a trajectory with a failed case (or a
    non-finite metric value) is dropped as a whole, and the table says how many were (``dropped``);
    fewer than two complete trajectories leave no sigma and the metric is refused. Missing cases
    (the sweep has not finished), a stored design that is not this study's sample, or changed
    settings are refused outright, as for Sobol'.
    """
    from SALib.analyze import morris as morris_analyze
    from .sampling import morris_matrix
    problems = []
    if stored_settings is not None and stored_settings != study.settings():
        problems.append(Problem("stored sampling settings (trajectories, levels, seed, bounds) differ from the "
                                "study file: elementary effects would be wrong", file=study.source))
    by_id = {r["case_id"]: r for r in records}
    k = len(study.parameters)
    size = k + 1
    n_rows = expected_rows(study)
    missing = [i for i in range(n_rows) if i not in by_id]
    if missing:
        problems.append(Problem(f"{len(missing)} of {n_rows} cases are missing: finish the sweep first",
                                file=study.source))
    X = morris_matrix(study)
    names = [p.name for p in study.parameters]
    if not problems and any(by_id[i]["overrides"] != dict(zip(names, map(float, X[i]))) for i in range(n_rows)):
        problems.append(Problem("stored cases do not match the study's sample", file=study.source))
    if problems:
        raise InputError(problems, "cannot analyse the study")
    r = n_rows // size
    ok_traj = [all(by_id[t * size + j]["status"] == "ok" for j in range(size)) for t in range(r)]
    n_failed_traj = r - sum(ok_traj)
    notes = []
    if n_failed_traj:
        n_failed = sum(by_id[i]["status"] != "ok" for i in range(n_rows))
        notes.append(f"Morris: {n_failed_traj} of {r} trajectories dropped for {n_failed} failed case(s); "
                     "rerun with --retry-failed to use them")
    prob = salib_problem(study)
    out = []
    for m in study.metrics:
        keep = []
        for t in range(r):
            if not ok_traj[t]:
                continue
            y = [by_id[t * size + j]["metrics"].get(m.name) for j in range(size)]
            if all(v is not None and np.isfinite(v) for v in y):
                keep.append(t)
        dropped = r - len(keep)
        if dropped > n_failed_traj:
            notes.append(f"Morris, {m.name}: {dropped - n_failed_traj} more trajectories dropped for non-finite "
                         "values of the metric")
        if len(keep) < 2:
            notes.append(f"Morris analysis of {m.name} refused: {len(keep)} complete trajectory(ies) of {r}; "
                         "it needs at least 2")
            continue
        rows = np.concatenate([np.arange(t * size, (t + 1) * size) for t in keep])
        y = np.array([by_id[i]["metrics"][m.name] for i in rows], float)
        res = morris_analyze.analyze(prob, X[rows], y, num_resamples=MORRIS_RESAMPLES,
                                     conf_level=MORRIS_CONF_LEVEL, num_levels=study.morris_levels, seed=study.seed)
        note = "metric constant over the sample" if np.ptp(y) == 0 else ""
        block = []
        for j, name in enumerate(names):
            mu_star, sigma = float(res["mu_star"][j]), float(res["sigma"][j])
            block.append({"metric": m.name, "parameter": name, "mu_star": mu_star,
                          "mu_star_conf": float(res["mu_star_conf"][j]), "mu": float(res["mu"][j]), "sigma": sigma,
                          "sigma_over_mu_star": sigma / mu_star if mu_star > 0 else float("nan"),
                          "trajectories": len(keep), "dropped": dropped, "note": note})
        block.sort(key=lambda row: -row["mu_star"])       # stable: ties keep the study's parameter order
        for rank, row in enumerate(block, 1):
            row["rank"] = rank
        out += block
    return pd.DataFrame(out, columns=MORRIS_COLUMNS), notes


def choice_summary(study: Study, cases: pd.DataFrame) -> pd.DataFrame:
    """One row per categorical parameter and choice: its cases, how many failed to fly and how many
    passed every limit, and the min / mean / max of every numeric metric over its cases."""
    rows = []
    metrics = [m.name for m in study.metrics if m.name != "passed"]
    for p in study.parameters:
        if not p.categorical or p.name not in cases:
            continue
        for choice in p.levels:
            sel = cases[cases[p.name] == choice]
            ok = sel[sel["status"] == "ok"]
            flags = [c for c in ok.columns if str(c).startswith("pass:")]
            passed = int(ok[flags].astype(bool).all(axis=1).sum()) if flags else len(ok)
            row = {"parameter": p.name, "choice": choice, "cases": len(sel), "failed": len(sel) - len(ok),
                   "passed_every_limit": passed}
            for m in metrics:
                v = pd.to_numeric(ok[m], errors="coerce") if m in ok else pd.Series(dtype=float)
                row.update({f"{m} min": v.min(), f"{m} mean": v.mean(), f"{m} max": v.max()})
            rows.append(row)
    return pd.DataFrame(rows)
