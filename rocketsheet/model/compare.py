"""Table 2: every method's apogee for a scenario, beside the field log's mean and SD."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from . import solver
from .fieldlog import field_log_stats
from .params import Scenario

METHODS = (
    ("simplified", "1 Simple analytical (Figure 22)"),
    ("numerical", "2 Numerical (Figures 23-26)"),
    ("fehskens_malewicki", "3 Fehskens-Malewicki (appendix)"),
    ("web_numerical", "4 Web-based numerical (Figure 31)"),
    ("converged", "2* Numerical, converged (dt -> 0)"),
)


@dataclass(frozen=True)
class MethodResults:
    """All methods for one scenario."""

    scenario: Scenario
    simplified: solver.SimplifiedResult
    numerical: solver.NumericalResult
    fehskens_malewicki: solver.FehskensMalewickiResult
    web_numerical: solver.WebNumericalResult
    converged: solver.ConvergedResult

    @property
    def discretisation_error_m(self) -> float:
        """Numerical apogee at the chosen dt minus the converged apogee, m."""
        return self.numerical.apogee_m - self.converged.apogee_m

    def apogees_m(self) -> dict[str, float]:
        return {key: getattr(self, key).apogee_m for key, _ in METHODS}

    def scalars(self, key: str) -> dict[str, float]:
        """The scalar results of one method (arrays left out), apogee first."""
        r = getattr(self, key)
        out = {"apogee_m": r.apogee_m}
        for f in dataclasses.fields(r):
            v = getattr(r, f.name)
            if not isinstance(v, np.ndarray):
                out[f.name] = float(v) if not isinstance(v, int) else v
        return out


def solve_all(scenario: Scenario) -> MethodResults:
    return MethodResults(
        scenario,
        solver.simplified(scenario.simplified),
        solver.numerical(scenario.numerical),
        solver.fehskens_malewicki(scenario.numerical),
        solver.web_numerical(scenario.web_numerical),
        solver.converged(scenario.numerical),
    )


def field_apogee_m() -> tuple[float, float, int]:
    """Table 1 apogee: mean, sample SD and count."""
    s = field_log_stats()["apogee_m"]
    return s.mean, s.stdev, s.count
