"""Unit conversions, one table against SI.

Nothing in rocketsheet multiplies by 3.28 inline: every conversion is named here.
"""

#: metres per international foot (exact, by definition).
M_PER_FT = 0.3048
#: feet per metre.
FT_PER_M = 1.0 / M_PER_FT
#: metres per second in one mile per hour (exact, by definition).
MPS_PER_MPH = 0.44704
#: miles per hour per metre per second (2.23694...).
MPH_PER_MPS = 1.0 / MPS_PER_MPH
#: The rounded factor Figure 22's sheet used: 56.62 m/s x 2.25 = 127.39 mph.
MPH_PER_MPS_FIGURE22 = 2.25
#: kilograms per gram.
KG_PER_G = 1e-3
#: standard gravity, m/s^2, for "G" units of acceleration in Table 1.
STANDARD_GRAVITY_MPS2 = 9.81
#: kilograms per avoirdupois pound (exact, by definition).
KG_PER_LB = 0.45359237
#: newtons per pound-force: a pound under standard gravity, 9.80665 m/s^2 (exact).
N_PER_LBF = KG_PER_LB * 9.80665
#: kilograms per slug: the mass a pound-force accelerates at 1 ft/s^2.
KG_PER_SLUG = N_PER_LBF / M_PER_FT
#: kg/m^3 per slug/ft^3.
KGM3_PER_SLUGFT3 = KG_PER_SLUG / M_PER_FT ** 3
