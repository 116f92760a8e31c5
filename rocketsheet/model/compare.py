"""Table 2: every method's apogee for a scenario, beside the field log's mean and SD, the
paper's printed values, and the physical reference (a thrust curve, propellant burned with
the impulse it delivers)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from . import solver
from .fieldlog import field_log_stats
from .params import Inputs, Scenario

METHODS = (
    ("simplified", "1 Simple analytical (Figure 22)"),
    ("numerical", "2 Numerical (Figures 23-26)"),
    ("converged", "2* Numerical, converged (dt -> 0)"),
    ("converged_burning", "2+ Same inputs, propellant burned, converged"),
    ("fehskens_malewicki", "3 Fehskens-Malewicki (appendix)"),
    ("web_numerical", "4 Web-based numerical (Figure 31)"),
    ("web_table2", "4' Same scheme, method 2's launch mass"),
    ("reference", "Physical reference: thrust curve"),
)

#: What each method does with the propellant's mass: "converged" is converged for its own mass
#: model, not for the rocket.
MASS_MODELS = {
    "simplified": "mo - mp/2 throughout (Eq 1)",
    "numerical": solver.MASS_MODELS["burnout"],
    "converged": solver.MASS_MODELS["burnout"],
    "converged_burning": solver.MASS_MODELS["impulse"],
    "fehskens_malewicki": "mo - mp/2 while thrusting (the appendix's average), then mo - mp",
    "web_numerical": "mo - (mp/Bt) t while thrusting, then mo - mp",
    "web_table2": "mo - (mp/Bt) t while thrusting, then mo - mp",
    "reference": "propellant burned with the impulse the curve delivers, mo - mp J(t)/I",
}

#: The paper's Table 2, m, by burn time (s): its methods 1-4 and RockSim (method 5).
PAPER_TABLE2 = {
    "simplified": {2.16: 96, 1.65: 105},
    "numerical": {2.16: 106, 1.65: 110},
    "fehskens_malewicki": {2.16: 118, 1.65: 122},
    "web_numerical": {1.65: 100},
    "rocksim": {1.65: 126},
}
#: Why a computed value differs from the paper's printed one.
TABLE2_NOTES = {
    "simplified": "the paper rounds to whole metres.",
    "numerical": "the paper's sheets stopped the thrust one row before the burn time (Figure "
                 "23's max speed, 45.684 m/s, is the speed at t = 1.60 s: --thrust-cutoff "
                 "before) and differ in details the paper does not print; here the engine "
                 "burns while t <= Bt and delivers the whole impulse.",
    "fehskens_malewicki": "the paper's online calculator used inputs it does not print (about "
                          "1 m higher).",
    "web_numerical": "the paper's 100 m is Figure 31's run on 0.2902 kg (0.245 kg dry + "
                     "0.0241 kg casing + 0.0211 kg propellant), which counts the engine twice "
                     "against Table 2's 0.246 kg that includes it; on Table 2's launch mass "
                     "the same scheme flies higher (4'). Its rows of dt while t < Bt deliver "
                     "more impulse than the engine's when Bt is not a whole number of steps.",
    "rocksim": "RockSim (method 5) is not computed here.",
}
#: Burn times of the paper's Table 2 columns, s.
TABLE2_BURN_TIMES = (2.16, 1.65)


def paper_table2_m(key: str, burn_time_s: float) -> float | None:
    """The paper's Table 2 value of a method at a burn time (within 5 ms), or None."""
    for bt, value in PAPER_TABLE2.get(key, {}).items():
        if abs(bt - burn_time_s) < 0.005:
            return value
    return None


@dataclass(frozen=True)
class MethodResults:
    """All methods for one scenario."""

    scenario: Scenario
    simplified: solver.SimplifiedResult
    numerical: solver.NumericalResult
    converged: solver.ConvergedResult
    converged_burning: solver.ConvergedResult
    fehskens_malewicki: solver.FehskensMalewickiResult
    web_numerical: solver.WebNumericalResult
    web_table2: solver.WebNumericalResult
    reference: object              #: rocketsheet.model.curve.CurveConvergedResult
    web_table2_inputs: Inputs      #: Figure 31's inputs on method 2's launch mass
    reference_inputs: Inputs       #: method 2's rocket with the motor's impulse and propellant
    motor: object                  #: rocketsheet.model.motors.Motor of the reference

    @property
    def discretisation_error_m(self) -> float:
        """Numerical apogee at the chosen dt minus the converged apogee, m."""
        return self.numerical.apogee_m - self.converged.apogee_m

    @property
    def mass_model_error_m(self) -> float:
        """Converged apogee with the sheet's mass model minus the same inputs' with the
        propellant burned, m."""
        return self.converged.apogee_m - self.converged_burning.apogee_m

    def apogees_m(self) -> dict[str, float]:
        return {key: getattr(self, key).apogee_m for key, _ in METHODS}

    def inputs_of(self, key: str) -> tuple[str, Inputs]:
        """(which of the scenario's inputs, the Inputs) a method ran on."""
        if key == "simplified":
            return "simplified", self.scenario.simplified
        if key == "web_numerical":
            return "web_numerical", self.scenario.web_numerical
        if key == "web_table2":
            return "web_numerical", self.web_table2_inputs
        if key == "reference":
            return "numerical", self.reference_inputs
        return "numerical", self.scenario.numerical

    def scalars(self, key: str) -> dict[str, float]:
        """The scalar results of one method (arrays left out), apogee first."""
        r = getattr(self, key)
        out = {"apogee_m": r.apogee_m}
        for f in dataclasses.fields(r):
            v = getattr(r, f.name)
            if not isinstance(v, np.ndarray):
                out[f.name] = float(v) if not isinstance(v, int) else v
        return out


def table2_inputs(p: Inputs, launch_mass_kg: float) -> Inputs:
    """Figure 31's inputs ``p`` on another launch mass (its payload kept)."""
    return p.replace(rest_mass_kg=launch_mass_kg - p.payload_mass_kg)


def solve_all(scenario: Scenario, motor=None) -> MethodResults:
    """Every method on ``scenario``; the physical reference flies ``motor`` (default: the
    shipped Estes D12 curve) on method 2's rocket, at the motor's own burn time."""
    from .curve import curve_converged, motor_inputs
    from .motors import preset_motor
    motor = preset_motor("Estes_D12") if motor is None else motor
    p = scenario.numerical
    web2 = table2_inputs(scenario.web_numerical, p.launch_mass_kg)
    ref = motor_inputs(p, motor)
    return MethodResults(
        scenario,
        solver.simplified(scenario.simplified),
        solver.numerical(p),
        solver.converged(p),
        solver.converged(p, mass="impulse"),
        solver.fehskens_malewicki(p),
        solver.web_numerical(scenario.web_numerical),
        solver.web_numerical(web2),
        curve_converged(ref, motor),
        web2, ref, motor,
    )


def solve_columns(scenarios, motor=None):
    """(columns, per_column) of `solve`: each (burn time, scenario) of ``scenarios`` solved
    by every method, in order, a scenario made only once the columns before it are solved;
    with ``motor``, per column the thrust curve against the constant thrust (else None)."""
    columns = [(bt, solve_all(scenario, motor)) for bt, scenario in scenarios]
    if motor is None:
        return columns, None
    from .curve import compare_motor
    return columns, [compare_motor(res.scenario.numerical, motor) for _, res in columns]


def field_apogee_m() -> tuple[float, float, int]:
    """Table 1 apogee: mean, sample SD and count."""
    s = field_log_stats()["apogee_m"]
    return s.mean, s.stdev, s.count
