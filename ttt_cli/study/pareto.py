"""Pareto fronts of a study: which cases no other case beats on every objective at once.

The rule (every objective turned into "lower is better" first, a maximised metric by its negative):
case *a* **dominates** case *b* when a is no worse than b in every objective and strictly better in
at least one (Pareto dominance as in Deb, *Multi-Objective Optimization using Evolutionary
Algorithms*, Wiley 2001, ch. 2). The front is every eligible case that no eligible case
dominates. Consequences, on purpose:

- **duplicates are all kept**: cases with identical objective values do not dominate each other, so
  when one is on the front every one is (they are different designs that reach the same trade, and a
  study's repeated levels are separate cases);
- **ties**: a case equal to another in one objective and worse in another is dominated;
- a case whose run failed, or with any objective NaN or infinite, is not eligible: never on the front
  and never dominating (an infinite value is a broken metric, not a best design).

Two objectives: one sort and a running minimum, O(n log n) (the staircase scan of Kung, Luccio &
Preparata, "On finding the maxima of a set of vectors", J. ACM 22 (1975)). Three: the same
lexicographic sweep, with a Fenwick tree (a binary indexed tree) over the ranks of the second objective
holding the least third objective seen, O(n log n) whatever the front's size. Four or more: the points
in lexicographic order (a dominating point always sorts before the points it dominates), then blocks
of points tested with numpy against the front found so far and against the earlier points of their
block; the cost grows with n times the front's size.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from .spec import ParetoSpec

BLOCK = 512        # points tested at once (3+ objectives): a block costs BLOCK x (front + BLOCK) x m booleans


def non_dominated(F) -> np.ndarray:
    """Boolean mask of the rows of ``F`` (n cases x m objectives, every one minimised) that no other row
    dominates. Rows with a NaN or infinite value are never on the front and never dominate."""
    F = np.asarray(F, dtype=float)
    if F.ndim != 2 or F.shape[1] < 1:
        raise ValueError(f"expected an (n cases, m objectives) array, got shape {F.shape}")
    keep = np.zeros(len(F), bool)
    ok = np.flatnonzero(np.isfinite(F).all(axis=1))
    if ok.size == 0:
        return keep
    G = F[ok]
    if G.shape[1] == 1:
        front = G[:, 0] == G[:, 0].min()
    elif G.shape[1] == 2:
        front = _front_2d(G)
    elif G.shape[1] == 3:
        front = _front_3d(G)
    else:
        front = _front_nd(G)
    keep[ok[front]] = True
    return keep


def _front_2d(G: np.ndarray) -> np.ndarray:
    """Sorted by (f1, f2): within a group of equal f1 only the group's least f2 can survive, and it
    survives when every earlier group (smaller f1) has a strictly larger least f2."""
    order = np.lexsort((G[:, 1], G[:, 0]))
    f1, f2 = G[order, 0], G[order, 1]
    n = len(f1)
    start = np.ones(n, bool)
    start[1:] = f1[1:] != f1[:-1]
    group = np.cumsum(start) - 1                      # group index of every sorted point
    group_min = f2[start]                             # sorted by f2 inside a group: its first is its least
    before = np.full(len(group_min), np.inf)          # least f2 over all groups with a smaller f1
    before[1:] = np.minimum.accumulate(group_min)[:-1]
    keep_sorted = (f2 == group_min[group]) & (group_min[group] < before[group])
    keep = np.zeros(n, bool)
    keep[order] = keep_sorted
    return keep


def _front_3d(G: np.ndarray) -> np.ndarray:
    """In lexicographic order a point's dominators are exactly the earlier points (not identical to it)
    with f2 <= its f2 and f3 <= its f3: a Fenwick tree over the ranks of f2 keeps the least f3 of the
    points seen so far per prefix of ranks, so each point costs O(log n) whatever the front's size.
    Identical points share one verdict, taken before any of them is added."""
    order = np.lexsort(G.T[::-1])
    S = G[order]
    n = len(S)
    ranks = np.searchsorted(np.unique(S[:, 1]), S[:, 1]) + 1          # 1-based ranks of f2
    f3 = S[:, 2].tolist()
    rk = ranks.tolist()
    size = int(ranks.max())
    tree = [np.inf] * (size + 1)
    new_group = np.ones(n, bool)
    new_group[1:] = (S[1:] != S[:-1]).any(axis=1)
    starts = np.flatnonzero(new_group).tolist() + [n]
    keep_sorted = np.zeros(n, bool)
    for a, b in zip(starts[:-1], starts[1:]):
        r, v = rk[a], f3[a]
        best, i = np.inf, r
        while i > 0:                      # least f3 among points seen with rank(f2) <= r
            if tree[i] < best:
                best = tree[i]
            i -= i & -i
        if best > v:
            keep_sorted[a:b] = True
            i = r                         # only a point on the front so far can matter later
            while i <= size:
                if v < tree[i]:
                    tree[i] = v
                i += i & -i
    keep = np.zeros(n, bool)
    keep[order] = keep_sorted
    return keep


def _dominated_by(P: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """For each row of P: does some row of Q dominate it? (P: b x m, Q: q x m; one objective at a time,
    so the temporaries are b x q, not b x q x m)"""
    if len(Q) == 0 or len(P) == 0:
        return np.zeros(len(P), bool)
    le = np.ones((len(P), len(Q)), bool)
    eq = np.ones((len(P), len(Q)), bool)
    for k in range(P.shape[1]):
        q, p = Q[None, :, k], P[:, k, None]
        le &= q <= p
        eq &= q == p
    return (le & ~eq).any(axis=1)       # no worse anywhere and not identical: better somewhere


def _front_nd(G: np.ndarray) -> np.ndarray:
    """Blocks in lexicographic order: a point is on the front when neither the front so far nor the
    points of its own block dominate it (only earlier points can; dominance is transitive, so testing
    against front members is enough for points of earlier blocks)."""
    order = np.lexsort(G.T[::-1])
    S = G[order]
    keep_sorted = np.zeros(len(S), bool)
    front = S[:0]
    for lo in range(0, len(S), BLOCK):
        blk = S[lo:lo + BLOCK]
        cand = ~_dominated_by(blk, front)
        if cand.any():
            idx = np.flatnonzero(cand)
            sub = blk[idx]
            cand[idx] = ~_dominated_by(sub, sub)       # a point never dominates itself (strict in one)
            front = np.concatenate([front, blk[cand]])
        keep_sorted[lo:lo + BLOCK] = cand
    keep = np.zeros(len(S), bool)
    keep[order] = keep_sorted
    return keep


def objective_matrix(values: pd.DataFrame, spec: ParetoSpec) -> np.ndarray:
    """The objectives as columns to minimise: each metric's column, negated where it is maximised
    (non-numeric or missing values become NaN)."""
    cols = []
    for o in spec.objectives:
        v = pd.to_numeric(values[o.metric.name], errors="coerce").to_numpy(dtype=float) \
            if o.metric.name in values else np.full(len(values), np.nan)
        cols.append(-v if o.sense == "max" else v)
    return np.column_stack(cols) if cols else np.zeros((len(values), 0))


def front_mask(cases: pd.DataFrame, spec: ParetoSpec, passed) -> tuple[np.ndarray, np.ndarray]:
    """(eligible, on the front) per row of a cases table (``status`` column, one column per metric).
    ``passed``: per row, True when every limit held. Eligible: the run finished, every objective is
    finite and, with ``passing_only``, every limit held."""
    F = objective_matrix(cases, spec)
    eligible = np.isfinite(F).all(axis=1)
    if "status" in cases:
        eligible &= (cases["status"] == "ok").to_numpy()
    if spec.passing_only:
        eligible &= np.asarray(passed, bool)
    F = np.where(eligible[:, None], F, np.nan)
    return eligible, non_dominated(F)


def passed_by_case(records: list[dict]) -> dict[int, bool]:
    """Per case id: True when the run finished and every limit held (the store's summary)."""
    return {r["case_id"]: bool(r["status"] == "ok" and (r.get("summary") or {}).get("passed", False))
            for r in records}


def pareto_table(cases: pd.DataFrame, spec: ParetoSpec, parameters: list[str], passed) -> tuple[
        pd.DataFrame, np.ndarray, np.ndarray, list[str]]:
    """The front as a table (case_id, parameters, objectives, passed; by case id), the eligible and
    front masks over ``cases`` rows, and notes on what was left out."""
    eligible, front = front_mask(cases, spec, passed)
    passed = np.asarray(passed, bool)
    cols = ["case_id"] + [p for p in parameters if p in cases] + [o.metric.name for o in spec.objectives]
    table = cases.loc[front, [c for c in cols if c in cases]].copy()
    table["passed"] = passed[front]
    table = table.sort_values("case_id", kind="stable").reset_index(drop=True)
    notes = []
    ok = (cases["status"] == "ok").to_numpy() if "status" in cases else np.ones(len(cases), bool)
    F = objective_matrix(cases, spec)
    n_nan = int((ok & ~np.isfinite(F).all(axis=1)).sum())
    if (~ok).any():
        notes.append(f"Pareto: {int((~ok).sum())} failed case(s) cannot be on the front")
    if n_nan:
        notes.append(f"Pareto: {n_nan} case(s) with a NaN or infinite objective left out of the front")
    if spec.passing_only:
        n_broke = int((ok & np.isfinite(F).all(axis=1) & ~passed).sum())
        if n_broke:
            notes.append(f"Pareto: {n_broke} case(s) that broke a limit left out (passing_only = true)")
    if len(cases) and not eligible.any():
        notes.append("Pareto: no eligible case, so the front is empty")
    return table, eligible, front, notes


def describe(spec: ParetoSpec) -> list[str]:
    """One line per objective, e.g. ``max:lca_supply_temp_degF: minimized (lower is better)``."""
    return [f"{o.metric.name}: " + ("minimized (lower is better)" if o.sense == "min" else
                                    "maximized (higher is better)") for o in spec.objectives]


def pareto_outputs(study, cases: pd.DataFrame, records: list[dict], out_dir) -> dict:
    """pareto.csv and what the Pareto sheet and pareto.png need, for a study with a ``[pareto]`` table:
    {"table", "sheet", "eligible", "front", "passed", "notes", "files"}."""
    spec = study.pareto
    by_id = passed_by_case(records)
    passed = np.array([by_id.get(int(i), False) for i in cases["case_id"]], bool) if len(cases) else \
        np.zeros(0, bool)
    if len(cases):
        table, eligible, front, notes = pareto_table(cases, spec, [p.name for p in study.parameters], passed)
    else:
        table = pd.DataFrame(columns=["case_id"] + [p.name for p in study.parameters] +
                             [o.metric.name for o in spec.objectives] + ["passed"])
        eligible = front = np.zeros(0, bool)
        notes = []
    path = Path(out_dir) / "pareto.csv"
    table.to_csv(path, index=False, float_format="%.9g", lineterminator="\n")
    n_pass = int(table["passed"].sum()) if len(table) else 0
    what = [f"objective {line}" for line in describe(spec)]
    what.append(f"{len(table)} of {len(cases)} cases on the front ({n_pass} passed every limit); "
                f"{int(eligible.sum())} eligible" + (" (passing_only: only cases that held every limit)"
                                                    if spec.passing_only else ""))
    what.append("a case is on the front when no eligible case is at least as good in every objective and better "
                "in one; cases with identical objectives are all kept")
    sheet = pd.concat([table, pd.DataFrame({"case_id": [""] + [f"note: {n}" for n in what + notes]})],
                      ignore_index=True)
    return {"table": table, "sheet": sheet, "eligible": eligible, "front": front, "passed": passed,
            "notes": notes, "files": [path]}
