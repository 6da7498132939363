"""The three-FMU closed loop of issue #5, defined once.

    SmaPid --T_cmd--> SmaWireThermal --T_wire--> SmaFinger --phi--> SmaPid

The paper's 0.4 s transport delay is replaced by the wire's heat balance: the thermal FMU runs
in driver mode (a current source that tracks the PID's temperature command), and the finger's
own delay is set to 0. The loop starts at rest at ambient: finger at 32 deg with the wire at
23 degC, wire at 23 degC in 23 degC air. The reference angle is a start value of the PID's
unconnected input `phi_ref`.

Every runner and every artefact is generated from this module, so there is no second copy of
the wiring: the scripted masters (fmpy_master, libcosim_master, ecos_master) take
`components()`, `CONNECTIONS` and `RECORD` as they are; ssp.py writes them into
SystemStructure.ssd and container.py into the fmucontainer description.
"""

import os

from .fmpy_master import Component, Connection

PHI_REF_DEG = 10.0
START_ANGLE_DEG = 32.0
AMBIENT_DEGC = 23.0

# The default experiment: long enough for the 10 deg step to settle, fine enough to resolve the
# PID's 10 ms sampling.
STOP_TIME = 20.0
STEP_SIZE = 1e-3

# Component name -> FMU file in the dist directory.
FMU_FILES = {
    "pid": "SmaPid.fmu",
    "thermal": "SmaWireThermal.fmu",
    "finger": "SmaFinger.fmu",
}

CONNECTIONS = (
    Connection("pid", "T_cmd", "thermal", "T_cmd"),
    Connection("thermal", "T_wire", "finger", "T_wire"),
    Connection("finger", "phi", "pid", "phi"),
)

# (component, variable) pairs every run records; all are Real outputs, so every master (and
# simulate_ssp, which records connectors only) can record them.
RECORD = (
    ("finger", "phi"),
    ("thermal", "T_wire"),
    ("pid", "T_cmd"),
    ("thermal", "i_wire"),
    ("finger", "xi"),
)


def start_values(phi_ref=PHI_REF_DEG):
    """Component name -> {variable: start value}. Python types follow the FMI types (bool for
    Boolean, int for Integer, float for Real), since the SSP and container writers serialise
    them by type. This loop is issue #5's: SmaPid runs the paper's strategy (0); the tracking
    strategy with the heat path in its internal model is cosim/tracking_thermal.py."""
    return {
        "pid": {"phi_ref": float(phi_ref), "strategy": 0},
        "thermal": {
            "driver": True,
            "T_wire0": AMBIENT_DEGC,
            "T_ambient": AMBIENT_DEGC,
        },
        "finger": {
            "delay": 0.0,
            "phi0": START_ANGLE_DEG,
            "T_phi0": AMBIENT_DEGC,
            "T_wire0": AMBIENT_DEGC,
        },
    }


def fmu_path(dist, name):
    return os.path.join(str(dist), FMU_FILES[name])


def components(dist, phi_ref=PHI_REF_DEG):
    """The system's components, FMUs taken from `dist`, in FMU_FILES order."""
    values = start_values(phi_ref)
    return [Component(name, fmu_path(dist, name), values[name]) for name in FMU_FILES]


def column(component, variable):
    """The result column of a recorded pair, as every runner names it."""
    return f"{component}.{variable}"


RECORD_COLUMNS = tuple(column(c, v) for c, v in RECORD)


def add_run_arguments(parser, out_default, out_help=None):
    """The command-line options every runner of this system shares."""
    parser.add_argument("--dist", default="dist", help="folder with the three FMUs")
    parser.add_argument("--out", default=out_default, help=out_help)
    parser.add_argument("--phi-ref", type=float, default=PHI_REF_DEG)
    parser.add_argument("--stop-time", type=float, default=STOP_TIME)
    parser.add_argument("--step", type=float, default=STEP_SIZE, help="communication step, s")
