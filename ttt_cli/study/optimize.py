"""Optimisation studies: scipy's differential evolution over the study's parameters, flying one
generation of missions at a time on the sweep's workers.

Why differential evolution (Storn & Price 1997, J. Global Optim. 11:341): it needs no gradients (a
limit margin is a max over a transient: piecewise smooth at best, and a failed case has no value at
all), keeps every design inside its bounds, takes integer and categorical variables by rounding
(Lampinen & Zelinka 1999), is deterministic with a seed, and is parallel by generation. With
``vectorized=True, updating="deferred"`` scipy hands the whole trial population to one call: that
batch is what the workers fly.

Constraints follow scipy's rule (Lampinen 2002): a feasible design beats an infeasible one, two
infeasible ones compare by their constraint violations, two feasible ones by the objective. The
violation of "every limit holds" is the sum of the failed limits' margins (each in its limit's unit,
°F for the bundled limits); of ``metric >= value`` the shortfall in the metric's unit. A case that
failed to fly gets :data:`FAILED_VIOLATION` on every constraint: worse than any design that flew.

Every evaluation is a case of the case store, numbered in the order the optimiser asks for it. A
rerun replays the optimiser from its seed: stored cases answer at once, so an interrupted
optimisation resumes where it stopped and a finished one is re-reported without a mission flown.
A design the optimiser asks for twice (rounding makes that common) is flown once.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from .metrics import compute_metrics
from .spec import ALL_LIMITS, ParameterRange, Study

FAILED_VIOLATION = 1.0e9       # every constraint of a case that did not fly: worse than any that did


@dataclass(frozen=True)
class Variable:
    """One design variable in the optimiser's coordinates: a number in [lo, hi], or the index of a
    choice (then lo = 0, hi = len(choices) - 1 and it is integral)."""

    name: str
    lo: float
    hi: float
    integer: bool = False
    choices: tuple[str, ...] = ()

    def value(self, x: float):
        """The override for optimiser coordinate ``x`` (template units, or the choice's name)."""
        if self.choices:
            return self.choices[int(min(max(round(x), 0), len(self.choices) - 1))]
        return float(round(x)) if self.integer else float(x)


def variables(study: Study, schema=None) -> list[Variable]:
    """The design variables; a parameter the workbook schema declares whole-numbered (a node count)
    is integral even when the study file does not say so."""
    out = []
    for p in study.parameters:
        if p.categorical:
            out.append(Variable(p.name, 0.0, float(len(p.levels) - 1), True, tuple(p.levels)))
            continue
        integer = p.integer or _schema_int(schema, p)
        out.append(Variable(p.name, p.bounds[0], p.bounds[1], integer))
    return out


def _schema_int(schema, p: ParameterRange) -> bool:
    return schema is not None and schema.has(p.name) and schema.param(p.name).kind == "int"


def decode(x: Sequence[float], vars_: Sequence[Variable]) -> dict:
    return {v.name: v.value(xi) for v, xi in zip(vars_, x)}


def objective_value(metrics: dict[str, float], study: Study) -> float:
    """The weighted sum to minimise (its negative when the study maximises); NaN when a metric is
    missing or not finite."""
    opt = study.optimize
    total = 0.0
    for name, weight in opt.objective:
        v = metrics.get(name)
        if v is None or not math.isfinite(v):
            return float("nan")
        total += weight * v
    return -total if opt.sense == "maximize" else total


def reported_objective(value: float, study: Study) -> float:
    """The objective as the user wrote it (a maximised sum is not negated)."""
    return -value if study.optimize.sense == "maximize" else value


def violations(record: dict, study: Study) -> np.ndarray:
    """One violation per constraint (>= 0; 0 is satisfied) of a stored case with its metrics."""
    cons = study.optimize.constraints
    if record["status"] != "ok" or record.get("metrics") is None:
        return np.full(len(cons), FAILED_VIOLATION)
    out = np.zeros(len(cons))
    for j, c in enumerate(cons):
        if c.metric == ALL_LIMITS:
            # a failed limit always counts, even one whose margin rounds to zero
            out[j] = sum(max(-r["margin"], 1e-6) for r in record["summary"]["limits"] if not r["passed"])
            continue
        v = record["metrics"].get(c.metric)
        if v is None or not math.isfinite(v):
            out[j] = FAILED_VIOLATION
        else:
            out[j] = max(0.0, c.value - v) if c.op == ">=" else max(0.0, v - c.value)
    return out


@dataclass
class Evaluation:
    """One design the optimiser asked for: its case, generation, objective (minimised form) and
    violations."""

    case_id: int
    generation: int
    overrides: dict
    objective: float
    violation: np.ndarray
    status: str

    @property
    def feasible(self) -> bool:
        return self.status == "ok" and not np.any(self.violation > 0) and math.isfinite(self.objective)


def evaluation(record: dict, generation: int, study: Study) -> Evaluation:
    """The evaluation of a case record carrying its metrics (see :func:`with_metrics`)."""
    obj = objective_value(record["metrics"], study) if record.get("metrics") else float("nan")
    return Evaluation(record["case_id"], generation, record["overrides"], obj, violations(record, study),
                      record["status"])


@dataclass
class OptimizationOutcome:
    evaluations: list[Evaluation] = field(default_factory=list)
    generations: int = 0               # generations after the initial population
    message: str = ""
    converged: bool = False

    def best(self) -> Evaluation | None:
        """The best design seen: the least objective among the feasible ones, else (none feasible) the
        least total violation. Never worse than the optimiser's own answer, which is one of these."""
        if not self.evaluations:
            return None
        feasible = [e for e in self.evaluations if e.feasible]
        if feasible:
            return min(feasible, key=lambda e: (e.objective, e.case_id))
        return min(self.evaluations, key=lambda e: (float(np.sum(e.violation)), e.case_id))

    def as_dict(self) -> dict:
        """What the case store keeps of the run besides the cases (for the reports)."""
        best = self.best()
        return {"generation_of_case": {str(e.case_id): e.generation for e in self.evaluations},
                "generations": self.generations, "message": self.message, "converged": self.converged,
                "best_case_id": None if best is None else best.case_id,
                "best_feasible": bool(best is not None and best.feasible)}


def initial_population(vars_: Sequence[Variable], size: int, seed: int) -> np.ndarray:
    """A Latin hypercube of ``size`` designs (McKay, Beckman & Conover 1979): every variable's range
    cut in ``size`` strata, each stratum sampled once. Integral variables are sampled over
    [lo - 0.5, hi + 0.5) so that each whole value is equally likely once rounded."""
    from scipy.stats import qmc
    u = qmc.LatinHypercube(d=len(vars_), rng=np.random.default_rng(seed)).random(size)
    lo = np.array([v.lo - 0.5 if v.integer else v.lo for v in vars_])
    hi = np.array([np.nextafter(v.hi + 0.5, -np.inf) if v.integer else v.hi for v in vars_])
    return lo + u * (hi - lo)


def _same_design(a: dict, b: dict) -> bool:
    """Equal designs, up to the rounding of scipy's scaling to [0, 1] and back."""
    return a.keys() == b.keys() and all(
        a[k] == b[k] if isinstance(a[k], str) or isinstance(b[k], str) else math.isclose(a[k], b[k], rel_tol=1e-9)
        for k in a)


class Stop(Exception):
    """Raised by an evaluator to end the optimisation early (``--fail-fast``)."""


def run_optimizer(study: Study, evaluate: Callable[[list[dict]], list[dict]], vars_: Sequence[Variable],
                  on_generation: Callable[[OptimizationOutcome], None] | None = None) -> OptimizationOutcome:
    """Minimise the study's objective subject to its constraints.

    ``evaluate(list of overrides) -> list of records`` flies (or looks up) one batch of designs and
    returns their case records, each with ``case_id``, ``status`` and ``metrics`` (the study's
    metrics, see :func:`~ttt_cli.study.metrics.with_metrics`), in the order asked. Designs already
    asked for are answered from memory, not passed on. ``on_generation`` is called after each
    generation (for the store's record of the run).
    """
    from scipy.optimize import NonlinearConstraint, differential_evolution
    opt = study.optimize
    outcome = OptimizationOutcome()
    memo: dict[str, Evaluation] = {}
    state = {"generations": 0}
    n_con = len(opt.constraints)
    init = initial_population(vars_, opt.population, opt.seed)
    initial = [decode(x, vars_) for x in init]

    def batch(X: np.ndarray) -> list[Evaluation]:
        X = np.atleast_2d(X.T) if X.ndim == 2 else np.atleast_2d(X)     # (S, N)
        designs = [decode(x, vars_) for x in X]
        keys = [json.dumps(d, sort_keys=True) for d in designs]
        new = list(dict.fromkeys(k for k in keys if k not in memo))
        if new:
            records = evaluate([json.loads(k) for k in new])
            for k, rec in zip(new, records):
                # scipy's callback ends each generation after the initial population (generation 0)
                gen0 = any(_same_design(rec["overrides"], d) for d in initial)
                e = evaluation(rec, 0 if gen0 else state["generations"] + 1, study)
                memo[k] = e
                outcome.evaluations.append(e)
        return [memo[k] for k in keys]

    def fun(X):
        # scipy's best1bin keeps the best member by energy: a NaN objective (a metric missing) must lose
        return np.array([e.objective if math.isfinite(e.objective) else np.inf for e in batch(X)])

    def con(X):
        return np.array([e.violation for e in batch(X)]).T.reshape(n_con, -1)

    def callback(intermediate_result):
        state["generations"] += 1
        outcome.generations = state["generations"]
        if on_generation:
            on_generation(outcome)

    constraints = (NonlinearConstraint(con, -np.inf, 0.0),) if n_con else ()
    bounds = [(v.lo, v.hi) for v in vars_]
    integrality = np.array([v.integer for v in vars_])
    try:
        res = differential_evolution(fun, bounds, maxiter=opt.generations, tol=opt.tolerance, atol=0.0,
                                     rng=np.random.default_rng(opt.seed), init=init, polish=False,
                                     updating="deferred", vectorized=True, constraints=constraints,
                                     integrality=integrality if integrality.any() else None, callback=callback)
    except Stop as exc:
        outcome.message = f"stopped early: {exc}"
    else:
        outcome.message = str(res.message)
        outcome.converged = bool(res.success) and outcome.generations < opt.generations
    if on_generation:
        on_generation(outcome)
    return outcome


HISTORY_COLUMNS = ["case_id", "generation", "status", "objective", "violation", "feasible", "best_so_far"]


def history_frame(study: Study, records: list[dict], run: dict | None):
    """The evaluation history, one row per case in the order flown: generation, objective (as the
    user wrote it), total constraint violation, feasible, the best feasible objective so far, then
    the design and every metric. ``records`` carry their metrics (:func:`with_metrics`); ``run`` is the
    store's record of the optimisation (which case belongs to which generation)."""
    import pandas as pd
    generation_of = (run or {}).get("generation_of_case", {})
    names = [p.name for p in study.parameters]
    rows, best = [], math.inf
    for r in sorted(records, key=lambda r: r["case_id"]):
        if str(r["case_id"]) not in generation_of:
            continue                      # a case of an abandoned path (see --retry-failed)
        e = evaluation(r, generation_of[str(r["case_id"])], study)
        if e.feasible:
            best = min(best, e.objective)
        row = {"case_id": e.case_id, "generation": e.generation, "status": e.status,
               "objective": reported_objective(e.objective, study), "violation": float(np.sum(e.violation)),
               "feasible": e.feasible,
               "best_so_far": reported_objective(best, study) if math.isfinite(best) else float("nan")}
        row.update({n: r["overrides"].get(n) for n in names})
        row.update(r.get("metrics") or {})
        rows.append(row)
    return pd.DataFrame(rows, columns=None if rows else HISTORY_COLUMNS + names)


def best_record(study: Study, records: list[dict], run: dict | None) -> dict | None:
    """The stored case of the optimisation's best design (see :meth:`OptimizationOutcome.best`)."""
    best_id = (run or {}).get("best_case_id")
    return next((r for r in records if r["case_id"] == best_id), None)
