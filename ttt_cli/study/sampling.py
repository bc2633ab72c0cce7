"""Case generation for designed studies: full-factorial grids, Saltelli/Sobol' samples and Morris
trajectories (SALib). An optimisation makes its own cases, a generation at a time (:mod:`.optimize`).

A case's identity is its position in the design: Sobol' matrices repeat points, Morris trajectories
can cross, and users type duplicate grid levels; each of those is a case of its own. A Morris design
is r trajectories of k + 1 consecutive cases (k parameters), trajectory t holding cases
t (k + 1) ... t (k + 1) + k.
"""
from __future__ import annotations

import itertools
import math
from typing import Iterator

from .spec import Study


def salib_problem(study: Study) -> dict:
    return {"num_vars": len(study.parameters), "names": [p.name for p in study.parameters],
            "bounds": [list(p.bounds) for p in study.parameters]}


def expected_rows(study: Study) -> int:
    """The number of cases, from the spec alone (nothing is generated)."""
    d = len(study.parameters)
    if study.method == "grid":
        return math.prod(len(p.levels) for p in study.parameters)
    if study.method == "morris":
        return study.morris_kept * (d + 1)
    if study.method == "optimize":      # at most: duplicates are flown once, and a converged run stops early
        return study.optimize.max_evaluations
    return study.sobol_n * (2 * d + 2 if study.second_order else d + 2)


def iter_cases(study: Study) -> Iterator[dict[str, float]]:
    """The study's cases as parameter overrides (template units), in a fixed order, one at a time.

    A grid is never held in memory; a Sobol' sample is one (rows x parameters) matrix, which the
    runner only asks for once the case count has been checked.
    """
    names = [p.name for p in study.parameters]
    if study.method == "optimize":
        raise ValueError("an optimisation's cases come from the optimiser, one generation at a time")
    if study.method == "grid":
        for combo in itertools.product(*(p.levels for p in study.parameters)):
            yield dict(zip(names, combo))
        return
    if study.method == "morris":
        for row in morris_matrix(study):
            yield dict(zip(names, (float(v) for v in row)))
        return
    from SALib.sample import sobol as sobol_sample
    # SALib only warns for a non-power-of-two N; the study loader has already rejected one
    X = sobol_sample.sample(salib_problem(study), study.sobol_n, calc_second_order=study.second_order,
                            scramble=True, seed=study.seed)
    for row in X:
        yield dict(zip(names, (float(v) for v in row)))


def morris_matrix(study: Study):
    """The Morris design (rows x parameters, template units): the same matrix for the same study and
    seed. With ``optimal_trajectories``, SALib keeps that many of the trajectories drawn, the most
    spread (Campolongo et al. 2007, by Ruano et al.'s local search)."""
    from SALib.sample import morris as morris_sample
    return morris_sample.sample(salib_problem(study), study.morris_r, num_levels=study.morris_levels,
                                optimal_trajectories=study.morris_optimal or None, local_optimization=True,
                                seed=study.seed)


def cases(study: Study) -> list[dict[str, float]]:
    """All cases as a list (small studies, analysis)."""
    return list(iter_cases(study))
