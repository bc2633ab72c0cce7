"""Time integration: our compiled NDF integrator, the Jacobian's sparsity and column groups, and the
driver that integrates onto the output grid."""
from .integrate import NDF, SolverSettings, SolverStats, integrate

__all__ = ["NDF", "SolverSettings", "SolverStats", "integrate"]
