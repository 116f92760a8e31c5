"""Physical inputs of every method, as frozen dataclasses in SI units.

One field per physical input. Every field's docstring (``Inputs.describe``) states its unit. The
constructor validates the values and raises :class:`InvalidInputs` with a one-line message.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from ..errors import InvalidInputs

THRUST_CUTOFFS = ("through", "before")
#: Thrust over weight at lift-off above this is no rocket's (an Estes D12 on a Big Dog: 4.3;
#: a fast high-power flight: tens), and the explicit sheet methods diverge.
MAX_THRUST_TO_WEIGHT = 100.0


def _input(default: Any, unit: str, doc: str, cli: str, *, minimum: float | None = None,
           maximum: float | None = None, strict: bool = True) -> Any:
    """A field with its unit, help text and CLI option name kept as metadata, and its
    physical range: from ``minimum`` (excluded when ``strict``) to ``maximum``, wide enough
    for any model or high-power rocket and narrow enough that no method overflows or runs
    without end (a drag coefficient of 1e308, a time step of 1e-9 s, g of 1e-300)."""
    return field(default=default, metadata={
        "unit": unit, "doc": doc, "cli": cli, "minimum": minimum, "maximum": maximum,
        "strict": strict})


@dataclass(frozen=True)
class Inputs:
    """Every physical input of the paper's methods, in SI units.

    Field names carry their unit (``_kg``, ``_s``, ``_m``); ``describe()`` lists them with their
    units and meanings.
    """

    engine_name: str = _input("D12-5", "", "engine designation", "engine-name")
    total_impulse_ns: float = _input(17.0, "N*s", "total impulse I", "total-impulse", minimum=0, maximum=1e6)
    burn_time_s: float = _input(1.65, "s", "thrust duration (burn time) Bt", "burn-time", minimum=0, maximum=1000)
    delay_time_s: float = _input(5.0, "s", "ejection delay after burnout", "delay-time",
                                 minimum=0, maximum=1000, strict=False)
    engine_mass_kg: float = _input(0.0471, "kg", "loaded engine mass (Figure 22, informative)",
                                   "engine-mass", minimum=0, maximum=1e4, strict=False)
    propellant_mass_kg: float = _input(0.021, "kg", "propellant mass mp", "propellant-mass",
                                       minimum=0, maximum=1e4)
    rocket_name: str = _input("B&D", "", "model rocket name", "rocket-name")
    rest_mass_kg: float = _input(0.235, "kg", "model mass at rest, incl. loaded engine, no payload",
                                 "rest-mass", minimum=1e-4, maximum=1e5, strict=False)
    payload_mass_kg: float = _input(0.011, "kg", "payload (altimeter + wires)", "payload-mass",
                                    minimum=0, maximum=1e5, strict=False)
    diameter_m: float = _input(0.051, "m", "body tube diameter", "diameter", minimum=1e-4, maximum=1,
                            strict=False)
    #: Cd and rho must be > 0: the Fehskens-Malewicki equations divide by k = 1/2 rho Cd A.
    drag_coefficient: float = _input(0.95, "1", "drag coefficient Cd", "drag-coefficient",
                                     minimum=1e-9, maximum=100, strict=False)
    air_density_kgm3: float = _input(1.22, "kg/m^3", "air density rho (at the pad)",
                                     "air-density", minimum=1e-9, maximum=1000,
                                     strict=False)
    g_mps2: float = _input(9.81, "m/s^2", "acceleration of gravity g", "g", minimum=0.1, maximum=1000,
                          strict=False)
    drag_factor_d: float = _input(0.5, "1", "drag effect factor d of Figure 22 (0 < d <= 1)",
                                  "drag-factor", minimum=0, maximum=1)
    dt_s: float = _input(0.05, "s", "time step Delta t of the numerical sheets", "dt",
                         minimum=1e-4, maximum=1, strict=False)
    thrust_cutoff: str = _input("through", "", "thrust on while t <= Bt ('through') or "
                                "t < Bt ('before')", "thrust-cutoff")
    density_scale_height_m: float = _input(9500.0, "m", "scale height H of rho = rho0*exp(-y/H) "
                                           "(Figure 31)", "scale-height", minimum=1, maximum=1e7,
                                           strict=False)
    parachute_diameter_m: float = _input(0.30, "m", "parachute diameter (Figure 31, informative)",
                                         "parachute-diameter", minimum=0, maximum=1000,
                                         strict=False)

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            name = "{" + f.name + "}"
            if f.type == "str" or isinstance(f.default, str):
                if not isinstance(value, str):
                    raise InvalidInputs(f"{name} must be text, not {_braces(value)}")
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise InvalidInputs(f"{name} must be a number, not {_braces(value)}")
            try:                 # a TOML integer has no bound: 10**400 is no float
                as_float = float(value)
            except OverflowError:            # out of every range: said as such below
                as_float = math.inf if value > 0 else -math.inf
            else:
                if not math.isfinite(as_float):
                    raise InvalidInputs(f"{name} must be a finite number, not {value!r}")
            object.__setattr__(self, f.name, as_float)
            lo, hi, strict = f.metadata["minimum"], f.metadata["maximum"], f.metadata["strict"]
            unit = f.metadata["unit"]
            text = f"{value:g}" if math.isfinite(as_float) else f"{str(value)[:12]}... (huge)"
            value = as_float
            shown = f"{name} = {text}{' ' + unit if unit not in ('', '1') else ''}"
            low = lo is not None and (value <= lo if strict else value < lo)
            if low or (hi is not None and value > hi):
                why = _WHY_POSITIVE.get(f.name, "") if low else ""
                rule = (f"{'>' if strict else '>='} {lo:g}" if lo is not None else "") + \
                    (" and " if lo is not None and hi is not None else "") + \
                    (f"<= {hi:g}" if hi is not None else "")
                raise InvalidInputs(f"{shown}: it must be {rule}{why}")
        if self.thrust_cutoff not in THRUST_CUTOFFS:
            raise InvalidInputs(f"{{thrust_cutoff}} must be one of {', '.join(THRUST_CUTOFFS)}, "
                                f"not {_braces(self.thrust_cutoff)}")
        if self.dt_s > self.burn_time_s:
            raise InvalidInputs(f"{{dt_s}} = {self.dt_s:g} s is longer than "
                                f"{{burn_time_s}} = {self.burn_time_s:g} s")
        if self.propellant_mass_kg >= self.launch_mass_kg:
            raise InvalidInputs(f"propellant mass {self.propellant_mass_kg:g} kg is not less than "
                                f"the launch mass {self.launch_mass_kg:g} kg")
        weight_n = self.launch_mass_kg * self.g_mps2
        if self.thrust_n <= weight_n:
            raise InvalidInputs(f"the rocket does not leave the pad: thrust {self.thrust_n:.4g} N "
                                f"< weight {weight_n:.4g} N")
        if self.thrust_n > MAX_THRUST_TO_WEIGHT * weight_n:
            raise InvalidInputs(f"thrust {self.thrust_n:.4g} N is more than "
                                f"{MAX_THRUST_TO_WEIGHT:g} times the weight {weight_n:.4g} N "
                                "(the physical range of a rocket's thrust-to-weight ratio)")

    # Derived quantities, each the formula the sheets use.
    @property
    def launch_mass_kg(self) -> float:
        """Lift-off mass mo = rest mass + payload, kg."""
        return self.rest_mass_kg + self.payload_mass_kg

    @property
    def burnout_mass_kg(self) -> float:
        """Mass after burnout mb = mo - mp, kg (numerical sheet, Figure 23)."""
        return self.launch_mass_kg - self.propellant_mass_kg

    @property
    def thrust_n(self) -> float:
        """Average thrust T = I / Bt, N."""
        return self.total_impulse_ns / self.burn_time_s

    @property
    def area_m2(self) -> float:
        """Frontal area A = pi*(d/2)^2, m^2."""
        return math.pi * (self.diameter_m / 2) ** 2

    @property
    def drag_constant_kg_per_m(self) -> float:
        """k = 1/2 * rho * Cd * A, kg/m, so that drag = k*V^2."""
        return 0.5 * self.air_density_kgm3 * self.drag_coefficient * self.area_m2

    def replace(self, **changes: Any) -> "Inputs":
        """A copy with some fields changed, validated again."""
        return dataclasses.replace(self, **changes)

    @classmethod
    def field_names(cls) -> list[str]:
        return [f.name for f in dataclasses.fields(cls)]

    @classmethod
    def describe(cls) -> list[tuple[str, str, str, str]]:
        """(field name, CLI option, unit, meaning) for every input."""
        return [(f.name, f.metadata["cli"], f.metadata["unit"], f.metadata["doc"])
                for f in dataclasses.fields(cls)]

    def as_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


_CLI_NAMES = {f.name: f.metadata["cli"] for f in dataclasses.fields(Inputs)}


def cli_message(e: InvalidInputs) -> str:
    """``e``'s message with each input named by its command-line option (``--dt``)."""
    return e.naming(lambda name: "--" + _CLI_NAMES.get(name, name))

#: Why an input must be positive, where it is not obvious.
_WHY_POSITIVE = {
    "air_density_kgm3": " (the Fehskens-Malewicki equations divide by k = 1/2 rho Cd A; for "
                        "an almost drag-free flight give a tiny value such as 1e-9)",
    "drag_coefficient": " (the Fehskens-Malewicki equations divide by k = 1/2 rho Cd A; for "
                        "an almost drag-free flight give a tiny value such as 1e-9)",
}


def _braces(value: Any) -> str:
    """A value shown in a message template: braces doubled so they stay literal."""
    return repr(value).replace("{", "{{").replace("}", "}}")


Inputs.__doc__ += "\n    Fields:\n\n" + "\n".join(
    f"    * ``{f.name}``: {f.metadata['doc']}"
    + (f", in {f.metadata['unit']}" if f.metadata["unit"] not in ("", "1") else "")
    for f in dataclasses.fields(Inputs))


@dataclass(frozen=True)
class Scenario:
    """The inputs of each method. The paper gives each figure its own inputs.

    ``sources`` names where each method's inputs came from (simplified, numerical, web
    numerical), e.g. ``("figure22", "figure23", "figure31")``; empty means ``name`` for all.
    """

    name: str
    simplified: Inputs
    numerical: Inputs
    web_numerical: Inputs
    sources: tuple[str, ...] = ()

    @classmethod
    def uniform(cls, name: str, inputs: Inputs) -> "Scenario":
        """One set of inputs applied to every method (a preset or a config file)."""
        return cls(name, inputs, inputs, inputs)

    def source(self, method: str) -> str:
        """Where the inputs of ``method`` ("simplified", "numerical", "web_numerical") came
        from."""
        if not self.sources:
            return self.name
        return self.sources[("simplified", "numerical", "web_numerical").index(method)]

    def map(self, change) -> "Scenario":
        """Apply ``change(inputs) -> inputs`` to every method's inputs."""
        return Scenario(self.name, change(self.simplified), change(self.numerical),
                        change(self.web_numerical), self.sources)
