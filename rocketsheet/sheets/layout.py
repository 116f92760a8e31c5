"""The workbook layout, defined once as data.

The builder writes these cells, the validator finds cells by these names and labels, and the
tests read the same definitions. Formulas are templates: ``{key}`` is replaced by the absolute
address of the cell with that key on the same sheet (``$B$6``), ``{r}`` by the current table
row, ``{p}`` by the previous table row, and ``{first}``/``{last}`` by the table's data rows.
Each sheet carries the inputs of its own figure.
"""

from __future__ import annotations

from ..model.units import M_PER_FT, MPS_PER_MPH
from .schema import Column, SheetLayout, Table
from .schema import input_cell as _in
from .schema import result_cell as _out


#: The legend of every sheet: inputs are marked by colour, fill and border (black-and-white
#: printers keep the last two).
INPUT_LEGEND = "Inputs: blue, on a pale blue boxed cell"

FT = f"{M_PER_FT:g}"          # 0.3048 m per ft
MPH = f"{MPS_PER_MPH:g}"      # 0.44704 m/s per mph
#: the burn-time comparison tolerance, as a fraction of dt (solver.TIME_TOLERANCE_PER_DT)
TOL = "1E-6"
#: The engine-on test of a table row, by thrust cut-off (as solver.thrust_on decides it).
THRUST_ON = {"through": "{time_r}<={burn_time}+{dt}*" + TOL,
             "before": "{time_r}<{burn_time}-{dt}*" + TOL}

# ---------------------------------------------------------------------------------------------
# Figure 22: simplified analytical method. Values in B (inputs) and C (results), units beside.

SIMPLIFIED = SheetLayout(
    title="Simplified",
    heading="Altitude Prediction Program",
    cells=(
        _in("programmer", "B2", "PROGRAMMER NAME:", None, fmt="@", name="ProgrammerName"),
        _in("engine_name", "B5", "Engine Name", "engine_name", fmt="@",
            name="Simplified_EngineName"),
        _in("impulse", "B6", "Total Impulse", "total_impulse_ns", "N-sec",
            name="Simplified_TotalImpulse"),
        _in("burn_time", "B7", "Thrust Duration", "burn_time_s", "Seconds",
            name="Simplified_BurnTime", aliases=("Burn Time", "Thrust Time")),
        _in("delay", "B8", "Delay Time", "delay_time_s", "Seconds", name="Simplified_DelayTime"),
        _in("engine_mass", "B9", "Engine Mass", "engine_mass_kg", "kg",
            name="Simplified_EngineMass"),
        _in("mp", "B10", "Propellant Mass", "propellant_mass_kg", "kg",
            name="Simplified_PropellantMass", aliases=("Propellant",)),
        _in("g", "B11", "g value in metric", "g_mps2", "m/sec^2", name="Simplified_Gravity",
            aliases=("g", "Gravity", "Gravity Acceleration")),
        _in("d", "B12", 'Drag effect factor "d"', "drag_factor_d", "",
            name="Simplified_DragFactor", aliases=("d", "Drag factor")),
        _in("model_name", "B14", "Model Name", "rocket_name", fmt="@",
            name="Simplified_ModelName"),
        _in("model_mass", "B15", "Model + Engine + Plugs + Igniter + Paper", "rest_mass_kg",
            "kg", name="Simplified_ModelMass", aliases=("Mass at rest (m)", "Model mass")),
        _in("payload", "B16", "Wires + Payload", "payload_mass_kg", "kg",
            name="Simplified_Payload", aliases=("Altimeter + wires", "Payload")),
        _out("mo", "B17", "Lift-off mass of model (mo)", "={model_mass}+{payload}", "kg",
             fmt="0.00000", name="Simplified_LiftoffMass", result="launch_mass_kg",
             aliases=("Lift-off mass", "Launch Mass")),
        _out("mb", "C19", "Burnout mass of model ( mb ) = mo - (mp/2)", "={mo}-{mp}/2", "kg",
             name="Simplified_BurnoutMass", result="burnout_mass_kg", eq="Eq 1",
             aliases=("Burnout mass",)),
        _out("wb", "C20", "Burnout mass as weight = mass x g", "={mb}*{g}", "N",
             name="Simplified_BurnoutWeight", result="burnout_weight_n", eq="Eq 2",
             aliases=("Burnout weight",)),
        _out("thrust", "C21", "Thrust (T)", "={impulse}/{burn_time}", "N",
             name="Simplified_Thrust", result="thrust_n", eq="Eq 3", aliases=("Thrust",)),
        _out("vmax", "C22", "Vmax - Max Velocity at Burn out",
             "=(({thrust}/{wb})-1)*{g}*{burn_time}", "m/sec", fmt="0.00",
             name="Simplified_Vmax", result="burnout_velocity_mps", eq="Eq 4",
             aliases=("Vmax", "Max Velocity at Burn out", "Burnout velocity")),
        _out("vmax_mph", "C23", "Vmax in more familiar MPH units", "={vmax}/" + MPH, "MPH",
             fmt="0.00", name="Simplified_VmaxMPH", result="burnout_velocity_mph", eq="Eq 5",
             aliases=("Vmax in MPH", "Vmax (mph)")),
        _out("vav", "C24", "V-average - on the way from ground to the burnout point",
             "={vmax}/2", "m/sec", fmt="0.00", name="Simplified_Vav",
             result="average_velocity_mps", eq="Eq 6", aliases=("V-average", "Vav")),
        _out("sb", "C26", "Sb = where the burnout occurs", "={vav}*{burn_time}", "m", fmt="0.00",
             name="Simplified_Sb", result="burnout_altitude_m", eq="Eq 7", aliases=("Sb",)),
        _out("sb_ft", "C27", "(ascend during thrusting in feet)", "={sb}/" + FT, "ft",
             fmt="0.00", name="Simplified_Sb_ft"),
        _out("sc", "C29", "Sc = Coasting distance above the burn -out point",
             "={vmax}^2/(2*{g})", "m", fmt="0.00", name="Simplified_Sc",
             result="coast_altitude_m", eq="Eq 8", aliases=("Sc", "Coasting distance")),
        _out("sc_ft", "C30", "(ascend during coasting in feet)", "={sc}/" + FT, "ft",
             fmt="0.00", name="Simplified_Sc_ft"),
        _out("st", "C32", "St =", "={sb}+{sc}", "m", fmt="0.00", name="Simplified_St",
             result="drag_free_apogee_m", eq="Eq 9", aliases=("St", "total ascend")),
        _out("s", "C35", "S =", "={st}*{d}", "m", fmt="0.00", name="Apogee_Simplified",
             result="apogee_m", eq="Eq 10", aliases=("S", "expected apogee")),
    ),
    notes=(
        ("E1", "ENGN 110"), ("A3", INPUT_LEGEND), ("A4", "ENGINE DATA"),
        ("D4", "Units"), ("D6", "metric"), ("D9", "metric"), ("D10", "metric"),
        ("A13", "MODEL DATA"), ("A18", "(including the engine & altimeter)"),
        ("E23", "Model rockets can go very fast. Be careful!"), ("E26", "above ground"),
        ("E32", "if taking off from a place like the moon with no air"),
        ("A33", "(total ascend or apogee)"), ("A34", 'Estimated "d" in equation 10 for DRAG'),
        ("A36", "(expected apogee)"),
    ),
)

# ---------------------------------------------------------------------------------------------
# Figures 23-26: numerical method. Parameters in A-C, summary in H-J, table from row 25.

NUMERICAL_TABLE = Table(
    header_row=25,
    first_col="A",
    columns=(
        Column("step", "Step (n)", "", "0", "=0", "={step_p}+1", None,
               aliases=("n", "Step", "Row", "Iteration"), optional=True),
        Column("time", "Time (sec)", "s", "0.00", "={step_r}*{dt}", "={step_r}*{dt}", "time_s",
               aliases=("Time", "t")),
        Column("thrust", "Engine Thrust (N)", "N", "0.000",
               "=IF({thrust_on},{thrust_n},0)", "=IF({thrust_on},{thrust_n},0)", "thrust_n",
               aliases=("Thrust", "Engine Thrust", "Thrust Force")),
        Column("drag", "Drag Force (N)", "N", "0.000", "=0",
               "=-0.5*{cd}*{rho}*{area}*{speed_p}^2", "drag_n", aliases=("Drag", "Drag Force")),
        Column("mass", "Mass (kg)", "kg", "0.000", "=IF({thrust_r}>0,{m0},{mb})",
               "=IF({thrust_r}>0,{m0},{mb})", "mass_kg", aliases=("Mass", "m"),
               optional=True),
        Column("net", "Net Force (N)", "N", "0.000", "={thrust_r}-{mass_r}*{g}+{drag_r}",
               "={thrust_r}-{mass_r}*{g}+{drag_r}", "net_force_n",
               aliases=("Net Force", "Net", "Force")),
        Column("acc", "Acceleration (m/sec^2)", "m/s^2", "0.000", "={net_r}/{mass_r}",
               "={net_r}/{mass_r}", "acceleration_mps2", aliases=("Acceleration", "a", "Acc")),
        Column("speed", "Speed (m/s)", "m/s", "0.000", "=0", "={speed_p}+{acc_r}*{dt}",
               "speed_mps", aliases=("Speed", "Velocity", "V")),
        Column("height", "Apogee (meters)", "m", "0.000", "=0", "={height_p}+{speed_r}*{dt}",
               "height_m", aliases=("Apogee", "Height", "Altitude", "Apogee (m)", "H")),
        Column("feet", "Apogee (Feet)", "ft", "0.000", "={height_r}/" + FT,
               "={height_r}/" + FT, "height_ft", aliases=("Height (ft)", "Altitude (ft)"),
               optional=True),
    ),
)

NUMERICAL = SheetLayout(
    title="Numerical",
    heading="Numerical method: B&D w/ D12-5 Engine",
    cells=(
        _in("programmer", "B2", "PROGRAMMER NAME:", None, fmt="@"),
        _in("rocket", "B4", "Rocket", "rocket_name", fmt="@", name="RocketName"),
        _in("m_rest", "B6", "Mass at rest (m)", "rest_mass_kg", "kg", fmt="0.000",
            name="RestMass", aliases=("Mass at rest", "Rocket mass", "Dry mass",
                                      "Model + Engine + Plugs + Igniter + Paper")),
        _in("payload", "B7", "Altimeter + wires", "payload_mass_kg", "kg", fmt="0.000",
            name="PayloadMass", aliases=("Payload", "Wires + Payload", "Altimeter")),
        _out("m0", "B8", "Launch Mass", "={m_rest}+{payload}", "kg", fmt="0.000",
             name="LaunchMass", result="launch_mass_kg",
             aliases=("Lift-off mass", "Liftoff mass", "Lift-off mass of model (mo)")),
        _in("mp", "B9", "Propellant", "propellant_mass_kg", "kg", fmt="0.000",
            name="PropellantMass", aliases=("Propellant Mass",)),
        _out("mb", "B10", "Mass after Burnout", "={m0}-{mp}", "kg", fmt="0.000",
             name="BurnoutMass", result="burnout_mass_kg", aliases=("Burnout mass",)),
        _in("diameter", "B11", "Diameter", "diameter_m", "m", fmt="0.000", name="Diameter",
            aliases=("Rocket Diameter", "Body diameter")),
        _out("area", "B12", "Area", "=PI()*({diameter}/2)^2", "m^2", fmt="0.0000000",
             name="Area", result="area_m2", aliases=("Frontal area", "Cross section area")),
        _in("rho", "B13", "rho (air density)", "air_density_kgm3", "kg/m^3", fmt="0.00",
            name="AirDensity", aliases=("rho", "Air Density", "density")),
        _in("g", "B14", "Gravity Acceleration", "g_mps2", "m/sec^2", fmt="0.00",
            name="Gravity", aliases=("g", "Gravity", "g value in metric")),
        _in("cd", "B15", "C (drag coefficient)", "drag_coefficient", "no unit", fmt="0.00",
            name="DragCoefficient", aliases=("Cd", "Drag Coefficient", "C")),
        _out("w0", "B16", "weight-(m*g)", "=-{m0}*{g}", "Newtons", fmt="0.00000",
             name="Weight", result="launch_weight_n", aliases=("Weight", "Launch weight")),
        _out("wb", "B17", "Weight after burnout", "=-{mb}*{g}", "Newtons", fmt="0.00000",
             name="WeightAfterBurnout", result="weight_after_burnout_n"),
        _in("dt", "B18", "Deltat", "dt_s", "s", fmt="0.000", name="Deltat",
            aliases=("Delta t", "dt", "Time step", "Time increment")),
        _in("impulse", "B19", "Engine impulse", "total_impulse_ns", "N-s", fmt="0.00",
            name="TotalImpulse", aliases=("Total Impulse", "Impulse")),
        _in("burn_time", "B20", "Burn time", "burn_time_s", "s", fmt="0.00", name="BurnTime",
            aliases=("Thrust Duration", "Thrust Time", "Burn")),
        _out("thrust_n", "B21", "Thrust Force = Impulse/Burn Time", "={impulse}/{burn_time}",
             "N", fmt="0.000", name="Thrust", result="thrust_n",
             aliases=("Thrust", "Thrust (T)", "Thrust Force")),
        _out("max_acc", "I6", "Max acceleration", "=MAX({acc_col})", "m/sec^2",
             name="MaxAcceleration_Numerical", result="max_acceleration_mps2",
             label_ref="H6", unit_ref="J6", aliases=("Max. acceleration",
                                                     "Maximum acceleration")),
        _out("max_acc_g", "I7", "Max acceleration in G", "={max_acc}/{g}", "G",
             name="MaxAccelerationG_Numerical", result="max_acceleration_g", label_ref="H7",
             unit_ref="J7"),
        _out("max_speed", "I8", "Max Speed", "=MAX({speed_col})", "m/sec",
             name="MaxSpeed_Numerical", result="max_speed_mps", label_ref="H8", unit_ref="J8",
             aliases=("Maximum speed", "Max velocity", "Maximum velocity")),
        _out("apogee", "I9", "Apogee:", "=MAX({height_col})", "meters",
             name="Apogee_Numerical", result="apogee_m", label_ref="H9", unit_ref="J9",
             aliases=("Apogee", "Max height", "Maximum altitude", "Max altitude")),
        _out("apogee_ft", "I10", "Apogee in feet", "={apogee}/" + FT, "feet",
             name="ApogeeFeet_Numerical", label_ref="H10", unit_ref="J10"),
        _out("apogee_time", "I11", "Time of apogee",
             "=INDEX({time_col},MATCH({apogee},{height_col},0))", "sec", fmt="0.00",
             name="ApogeeTime_Numerical", result="apogee_time_s", label_ref="H11",
             unit_ref="J11", aliases=("Time at apogee", "Apogee time")),
        _out("check", "I12", "Table check",
             '=IF(MIN({speed_col})<0,"OK","extend the table: the speed never turns negative")',
             "", fmt="General", name="TableCheck_Numerical", label_ref="H12"),
    ),
    notes=(
        ("A3", INPUT_LEGEND), ("C4", "5.1 cm DIA"), ("B5", "Amount"), ("C5", "UNITS"),
        ("D6", "Incl. engine"), ("D7", "Payload"), ("D8", "Incl. Payload"),
        ("D15", "0.77 + 25% (lug effect)"),
        # Signed forces, so that a literal reading gives the right sign: up is positive, the
        # weight and the drag (while climbing) are negative numbers, and the net force is
        # their plain sum.
        ("F14", "Thrust = Impulse / Burn Time: up, a positive number"),
        ("F15", "Weight = - Mass * g: down, a negative number (B16, B17)"),
        ("F16", "Drag = -0.5 * Cd * rho * Area * Speed^2: down, a negative number"),
        ("F17", "Net force = Thrust + Weight + Drag (add the signed forces); "
                "Acceleration = Net force / Mass"),
        ("F18", "Speed(t) = Speed(t-1) + a * Delta t"),
        ("F19", "Height(t) = Height(t-1) + Speed(t) * Delta t"),
        ("F20", "It is NOT a free fall after apogee."),
        ("F21", "Engine on while t <= Burn time (t = n * Deltat, compared within Deltat*1E-6)"),
        ("F22", "Mass and weight change on the first row with no thrust (engine stop)"),
    ),
    table=NUMERICAL_TABLE,
)

# ---------------------------------------------------------------------------------------------
# Method 3: Fehskens-Malewicki closed form, with Figure 23's inputs.

FEHSKENS_MALEWICKI = SheetLayout(
    title="Fehskens-Malewicki",
    heading="Fehskens-Malewicki single-stage equations (method 3, appendix)",
    cells=(
        _in("programmer", "B2", "PROGRAMMER NAME:", None, fmt="@"),
        _in("m_rest", "B5", "Mass at rest (m)", "rest_mass_kg", "kg", fmt="0.000",
            name="FM_RestMass", aliases=("Mass at rest", "Rocket mass")),
        _in("payload", "B6", "Altimeter + wires", "payload_mass_kg", "kg", fmt="0.000",
            name="FM_PayloadMass", aliases=("Payload",)),
        _in("mp", "B7", "Propellant", "propellant_mass_kg", "kg", fmt="0.000",
            name="FM_PropellantMass", aliases=("Propellant Mass",)),
        _in("impulse", "B8", "Engine impulse", "total_impulse_ns", "N-s", fmt="0.00",
            name="FM_TotalImpulse", aliases=("Total Impulse", "Impulse")),
        _in("burn_time", "B9", "Burn time (tb)", "burn_time_s", "s", fmt="0.00",
            name="FM_BurnTime", aliases=("Burn time", "tb", "Thrust Duration")),
        _in("diameter", "B10", "Diameter", "diameter_m", "m", fmt="0.000", name="FM_Diameter"),
        _in("rho", "B11", "rho (air density)", "air_density_kgm3", "kg/m^3", fmt="0.00",
            name="FM_AirDensity", aliases=("rho", "Air Density")),
        _in("cd", "B12", "C (drag coefficient)", "drag_coefficient", "no unit", fmt="0.00",
            name="FM_DragCoefficient", aliases=("Cd", "Drag Coefficient")),
        _in("g", "B13", "Gravity Acceleration", "g_mps2", "m/sec^2", fmt="0.00",
            name="FM_Gravity", aliases=("g", "Gravity")),
        _out("m0", "B15", "Launch Mass (mo)", "={m_rest}+{payload}", "kg", fmt="0.0000",
             name="FM_LaunchMass", result="launch_mass_kg", aliases=("Launch Mass",)),
        _out("m", "B16", "Average thrusting mass m = mo - mp/2", "={m0}-{mp}/2", "kg",
             fmt="0.0000", name="FM_ThrustingMass", result="thrusting_mass_kg",
             aliases=("Average thrusting mass", "m")),
        _out("mb", "B17", "Burnout mass mb = mo - mp", "={m0}-{mp}", "kg", fmt="0.0000",
             name="FM_BurnoutMass", result="burnout_mass_kg", aliases=("Burnout mass", "mb")),
        _out("area", "B18", "Frontal area A", "=PI()*({diameter}/2)^2", "m^2", fmt="0.0000000",
             name="FM_Area", result="area_m2", aliases=("Area",)),
        _out("k", "B19", "k = 1/2 rho Cd A", "=0.5*{rho}*{cd}*{area}", "kg/m", fmt="0.0000000",
             name="FM_k", result="drag_constant_kg_per_m", aliases=("k",)),
        _out("f", "B20", "Average thrust F = I / tb", "={impulse}/{burn_time}", "N",
             fmt="0.000", name="FM_Thrust", result="thrust_n", aliases=("Thrust", "F")),
        _out("q", "B21", "q = SQRT(k (F - m g))", "=SQRT({k}*({f}-{m}*{g}))", "N/s",
             fmt="0.00000", name="FM_q"),
        _out("vb", "B22", "Burnout velocity vb",
             "=SQRT(({f}-{m}*{g})/{k})*TANH({burn_time}/{m}*{q})", "m/s", fmt="0.00",
             name="FM_BurnoutVelocity", result="burnout_velocity_mps",
             aliases=("Burnout velocity", "vb")),
        _out("yb", "B23", "Burnout altitude yb", "={m}/{k}*LN(COSH({burn_time}/{m}*{q}))", "m",
             fmt="0.00", name="FM_BurnoutAltitude", result="burnout_altitude_m",
             aliases=("Burnout altitude", "yb")),
        _out("yc", "B24", "Coast altitude yc", "={mb}/(2*{k})*LN({k}*{vb}^2/({mb}*{g})+1)", "m",
             fmt="0.00", name="FM_CoastAltitude", result="coast_altitude_m",
             aliases=("Coast altitude", "yc")),
        _out("tc", "B25", "Coast time tc", "=SQRT({mb}/({g}*{k}))*ATAN({vb}*SQRT({k}/({g}*{mb})))",
             "s", fmt="0.00", name="FM_CoastTime", result="coast_time_s",
             aliases=("Coast time", "tc")),
        _out("apogee", "B26", "Apogee = yb + yc", "={yb}+{yc}", "m", fmt="0.00",
             name="Apogee_FM", result="apogee_m", aliases=("Apogee",)),
        _out("apogee_time", "B27", "Time of apogee = tb + tc", "={burn_time}+{tc}", "s",
             fmt="0.00", name="ApogeeTime_FM", result="apogee_time_s"),
    ),
    notes=(
        ("A3", INPUT_LEGEND),
        ("D22", "vb = SQRT((F - m g)/k) * TANH(tb/m * SQRT(k (F - m g)))"),
        ("D23", "yb = m/k * LN(COSH(tb/m * SQRT(k (F - m g))))"),
        ("D24", "yc = mb/(2k) * LN(k vb^2/(mb g) + 1)"),
        ("D25", "tc = SQRT(mb/(g k)) * ATAN(vb * SQRT(k/(g mb)))"),
    ),
)

# ---------------------------------------------------------------------------------------------
# Method 4: the web-based numerical tool, Figure 31.

WEB_TABLE = Table(
    header_row=26,
    first_col="A",
    columns=(
        Column("step", "Step (n)", "", "0", "=0", "={step_p}+1", None, optional=True),
        Column("time", "Time t", "s", "0.00", "={step_r}*{dt}", "={step_r}*{dt}", "time_s",
               aliases=("Time", "t")),
        Column("rho", "Air Density rho", "kg/m^3", "0.00000", "={rho0}",
               "={rho0}*EXP(-{alt_p}/{scale})", "air_density_kgm3", aliases=("rho", "Density")),
        Column("drag", "Drag Force Fd", "N", "0.00000", "=0",
               "=0.5*{cd}*{rho_r}*{area}*{speed_p}*ABS({speed_p})", "drag_n",
               aliases=("Fd", "Drag")),
        Column("thrust", "Thrust Ft", "N", "0.00",
               "=IF({thrust_on},{thrust_n},0)", "=IF({thrust_on},{thrust_n},0)", "thrust_n",
               aliases=("Ft", "Thrust")),
        Column("mass", "Mass M", "kg", "0.00000", "=MAX({m0}-{dec}*{time_r},{mb})",
               "=MAX({m0}-{dec}*{time_r},{mb})", "mass_kg", aliases=("M", "Mass")),
        Column("net", "Net Force F", "N", "0.00000", "={thrust_r}-{mass_r}*{g}-{drag_r}",
               "={thrust_r}-{mass_r}*{g}-{drag_r}", "net_force_n", aliases=("F", "Net Force")),
        Column("acc", "Acceleration Acc", "m/s^2", "0.00000", "={net_r}/{mass_r}",
               "={net_r}/{mass_r}", "acceleration_mps2", aliases=("Acc", "Acceleration")),
        Column("speed", "Velocity V", "m/s", "0.00000", "={acc_r}*{dt}",
               "={speed_p}+{acc_r}*{dt}", "speed_mps", aliases=("V", "Velocity")),
        Column("alt", "Altitude Y", "m", "0.00000", "={speed_r}*{dt}+0.5*{acc_r}*{dt}^2",
               "={alt_p}+{speed_r}*{dt}+0.5*{acc_r}*{dt}^2", "altitude_m",
               aliases=("Y", "Altitude")),
    ),
)

WEB_NUMERICAL = SheetLayout(
    title="Web Numerical",
    heading="Model Rocketry Simulator, web-based numerical tool (method 4, Figure 31)",
    cells=(
        _in("programmer", "B2", "PROGRAMMER NAME:", None, fmt="@"),
        _in("m_rest", "B5", "Rocket mass incl. loaded engine", "rest_mass_kg", "kg",
            fmt="0.0000", name="Web_RestMass",
            aliases=("Rocket Mass", "Mass at rest (m)", "Starting mass")),
        _in("payload", "B6", "Payload", "payload_mass_kg", "kg", fmt="0.0000",
            name="Web_PayloadMass"),
        _out("m0", "B7", "Starting mass", "={m_rest}+{payload}", "kg", fmt="0.0000",
             name="Web_StartingMass", result="launch_mass_kg", aliases=("Launch Mass",)),
        _in("mp", "B8", "Propellant Mass", "propellant_mass_kg", "kg", fmt="0.0000",
            name="Web_PropellantMass", aliases=("Propellant",)),
        _out("mb", "B9", "Mass after burnout", "={m0}-{mp}", "kg", fmt="0.0000",
             name="Web_BurnoutMass", result="burnout_mass_kg"),
        _in("impulse", "B10", "Impulse", "total_impulse_ns", "N-s", fmt="0.00",
            name="Web_TotalImpulse", aliases=("Total Impulse", "Engine impulse")),
        _in("burn_time", "B11", "Burn Time", "burn_time_s", "s", fmt="0.0000",
            name="Web_BurnTime", aliases=("Thrust Duration",)),
        _out("thrust_n", "B12", "Thrust = Impulse / Burn Time", "={impulse}/{burn_time}", "N",
             fmt="0.00", name="Web_Thrust", result="thrust_n", aliases=("Thrust",)),
        _out("dec", "B13", "Mass Decrement = Propellant / Burn Time", "={mp}/{burn_time}", "kg/s",
             fmt="0.000000", name="Web_MassDecrement", result="mass_decrement_kgps",
             aliases=("Mass Decrement",)),
        _in("diameter", "B14", "Rocket Diameter", "diameter_m", "m", fmt="0.000",
            name="Web_Diameter", aliases=("Diameter",)),
        _out("area", "B15", "Area of Rocket", "=PI()*({diameter}/2)^2", "m^2",
             fmt="0.0000000", name="Web_Area", result="area_m2", aliases=("Area",)),
        _in("rho0", "B16", "Air Density", "air_density_kgm3", "kg/m^3", fmt="0.00",
            name="Web_AirDensity", aliases=("rho", "rho0")),
        _in("scale", "B17", "Density scale height", "density_scale_height_m", "m", fmt="0",
            name="Web_ScaleHeight", aliases=("Scale height",)),
        _in("cd", "B18", "Drag Coefficient", "drag_coefficient", "", fmt="0.00",
            name="Web_DragCoefficient", aliases=("Cd", "C (drag coefficient)")),
        _in("g", "B19", "Gravitational Constant", "g_mps2", "m/s^2", fmt="0.0",
            name="Web_Gravity", aliases=("g", "Gravity")),
        _in("dt", "B20", "Time Increment", "dt_s", "s", fmt="0.00", name="Web_Deltat",
            aliases=("dt", "Deltat")),
        _in("eject", "B21", "Eject Time", "delay_time_s", "s", fmt="0.0", name="Web_EjectTime"),
        _in("chute", "B22", "Parachute/sheet Diameter", "parachute_diameter_m", "m",
            fmt="0.00", name="Web_ParachuteDiameter"),
        _out("apogee", "I6", "Apogee:", "=MAX({alt_col})", "m", fmt="0.00000",
             name="Apogee_Web", result="apogee_m", label_ref="H6", unit_ref="J6",
             aliases=("Apogee",)),
        _out("apogee_time", "I7", "Time of apogee",
             "=INDEX({time_col},MATCH({apogee},{alt_col},0))", "s", fmt="0.00",
             name="ApogeeTime_Web", result="apogee_time_s", label_ref="H7", unit_ref="J7"),
        _out("max_speed", "I8", "Max velocity", "=MAX({speed_col})", "m/s", fmt="0.00000",
             name="MaxSpeed_Web", result="max_speed_mps", label_ref="H8", unit_ref="J8"),
        _out("check", "I9", "Table check",
             '=IF(MIN({speed_col})<0,"OK","extend the table: the speed never turns negative")',
             "", fmt="General", name="TableCheck_Web", label_ref="H9"),
    ),
    notes=(
        ("A3", INPUT_LEGEND),
        ("D5", "Figure 31: dry 0.245 kg + casing 0.0241 kg + propellant 0.0211 kg"),
        ("D17", "rho = rho0 * EXP(-Y/H), Y of the previous row"),
        ("D12", "Thrust on while t < Burn Time"),
        ("D13", "M = MAX(mo - decrement * t, mo - mp)"),
    ),
    table=WEB_TABLE,
    cutoff="before",
)

# ---------------------------------------------------------------------------------------------
# Table 1: the field log. Built from fieldlog.COLUMNS; layout constants here.

FIELD_LOG_TITLE = "Field Log"
FIELD_LOG_HEADER_ROW = 4
FIELD_LOG_STATS = (  # label, spreadsheet function, ColumnStats attribute
    ("Count", "COUNT", "count"),
    ("Mean", "AVERAGE", "mean"),
    ("Sample SD", "STDEV", "stdev"),
    ("Minimum", "MIN", "minimum"),
    ("Maximum", "MAX", "maximum"),
)

# ---------------------------------------------------------------------------------------------
# The sheets the builder adds for the comparison with measured flights (sheets.flights) and
# for Table 2's flights at the other burn time (sheets.runs): titles here, where the grader
# reads them without the builder's openpyxl.

FLIGHTS_TITLE = "Flights"
RUNS_TITLE = "Runs"
#: each sheet's title in A1, by which the grader knows the builder's own sheet
FLIGHTS_HEADING = "Flights: the model against the launches of Table 1"
RUNS_HEADING = "Runs for Table 2: the flights no method sheet flies"

# ---------------------------------------------------------------------------------------------
# Table 2: the comparison sheet.

COMPARISON_TITLE = "Comparison"
#: (method label, defined name of its apogee, Table 2 at 2.16 s, at 1.65 s: numbers, m)
COMPARISON_ROWS = (
    ("1 Simple Analytical", "Apogee_Simplified", 96, 105),
    ("2 Numerical Analytical", "Apogee_Numerical", 106, 110),
    ("3 Web Based Calculator (Fehskens-Malewicki)", "Apogee_FM", 118, 122),
    ("4 Web Based Numerical", "Apogee_Web", None, 100),      # Table 2: N/A at 2.16 s
)

SHEETS = (SIMPLIFIED, NUMERICAL, FEHSKENS_MALEWICKI, WEB_NUMERICAL)


def field_log_name(key: str, attr: str) -> str:
    """Defined name of one field-log statistic, e.g. FieldLog_apogee_m_mean."""
    return f"FieldLog_{key}_{attr}"
