"""Labels a team writes for its inputs, as the role words read them (after the label is
normalised: case, units in brackets): the air density written "rho air" is the density in a
sheet in US units, where its value (0.002377 slug/ft^3) does not tell it."""

from __future__ import annotations

import pytest

from rocketsheet.grading.locate import normalise
from rocketsheet.grading.vocabulary import names


@pytest.mark.parametrize("label", ["rho air", "Rho of air", "air rho", "Air density (kg/m^3)",
                                   "rho (slug/ft^3)", "Luftdichte", "rho air density"])
def test_air_density_labels(label):
    assert names("rho", normalise(label)[0])


@pytest.mark.parametrize("label", ["Rocket mass", "rho air speed", "Cd"])
def test_other_labels_are_not_the_density(label):
    assert not names("rho", normalise(label)[0])
