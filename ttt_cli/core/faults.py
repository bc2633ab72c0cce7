"""What the guarded plugin models of one aircraft share: the mission time of the evaluation in
progress, and the first non-finite output the solver has not yet recovered from.

A NaN at a trial point of the solver (a Newton iterate, a Jacobian column) is not yet a failure: BDF
answers a non-finite right-hand side by retrying with a smaller step, as it does for the built-in
models. So while the solver runs, a guarded model records the fault here instead of raising; an
accepted step clears it, and if the solver then fails, the recorded fault is what gets reported.
Outside the solver (initial states, the output sampling) a fault raises at once.
"""
from __future__ import annotations


class FaultMonitor:
    __slots__ = ("t", "defer", "pending", "phase", "active")

    def __init__(self):
        self.t = 0.0          # mission time (scalar, or the output grid while sampling)
        self.defer = False    # True while the solver integrates: record non-finite outputs, do not raise
        self.pending = None   # the first ModelError since the solver's last accepted step
        self.phase = None     # "settle" while the initial state is trimmed
        self.active = False   # any guarded model attached

    def step_accepted(self) -> None:
        """The solver accepted a step: a fault recorded at its trial points was recovered from."""
        self.pending = None
