"""The two co-simulation loops a study can run, wired as in tests/cosim.

- `two_fmu`: the paper's loop (Fig. 7), SmaPid.T_cmd -> SmaFinger.T_wire, SmaFinger.phi ->
  SmaPid.phi; the finger's own input delay (0.4 s by default) stands for the wire's lag.
  Start values as tests/cosim/closed_loop.py: from rest at 32 deg, wire at ambient.
- `three_fmu`: issue #5's loop, SmaPid -> SmaWireThermal (driver mode) -> SmaFinger (delay 0)
  -> SmaPid, start values as tests/cosim/system.py.

A study adds its own start values on top of `default_starts`; in the two-FMU loop a SmaPid
with an internal finger model (the tracking strategy) gets the finger's start state too. Every run records the finger's
angle and the PID's temperature command at every communication point; the metrics and the
trajectory envelope are computed from those two signals.
"""

from dataclasses import dataclass

START_ANGLE_DEG = 32.0
AMBIENT_DEGC = 23.0
# reference angle unless the study sets, varies or schedules pid.phi_ref (tests/cosim/system.py)
PHI_REF_DEG = 10.0


@dataclass(frozen=True)
class Connection:
    """Output `src_var` of component `src` feeds input `dst_var` of `dst`."""

    src: str
    src_var: str
    dst: str
    dst_var: str


@dataclass(frozen=True)
class System:
    name: str
    # component name -> FMU file name in the dist directory, in stepping order
    fmus: dict
    connections: tuple
    default_starts: dict
    # (component, variable, from component): start values copied from another component when
    # the FMU declares the variable and the study does not set it
    mirrored_starts: tuple = ()


# (component, variable) the runs record, in this order.
PHI = ("finger", "phi")
T_CMD = ("pid", "T_cmd")
RECORD = (PHI, T_CMD)
# The reference input, unconnected in both loops.
REFERENCE = ("pid", "phi_ref")

SYSTEMS = {
    "two_fmu": System(
        name="two_fmu",
        fmus={"pid": "SmaPid.fmu", "finger": "SmaFinger.fmu"},
        connections=(
            Connection("pid", "T_cmd", "finger", "T_wire"),
            Connection("finger", "phi", "pid", "phi"),
        ),
        default_starts={
            "pid": {"phi_ref": PHI_REF_DEG},
            "finger": {"phi0": START_ANGLE_DEG, "T_phi0": AMBIENT_DEGC, "T_wire0": AMBIENT_DEGC},
        },
        # the tracking strategy's internal finger (SmaPid's finger parameters, same names)
        # starts where the plant starts, as in tests/cosim/closed_loop.py
        mirrored_starts=tuple(("pid", v, "finger") for v in ("phi0", "T_phi0", "T_wire0")),
    ),
    "three_fmu": System(
        name="three_fmu",
        fmus={"pid": "SmaPid.fmu", "thermal": "SmaWireThermal.fmu", "finger": "SmaFinger.fmu"},
        connections=(
            Connection("pid", "T_cmd", "thermal", "T_cmd"),
            Connection("thermal", "T_wire", "finger", "T_wire"),
            Connection("finger", "phi", "pid", "phi"),
        ),
        default_starts={
            "pid": {"phi_ref": PHI_REF_DEG, "strategy": 0},  # issue #5's loop runs the paper strategy (tests/cosim/system.py)
            "thermal": {"driver": True, "T_wire0": AMBIENT_DEGC, "T_ambient": AMBIENT_DEGC},
            "finger": {"delay": 0.0, "phi0": START_ANGLE_DEG, "T_phi0": AMBIENT_DEGC,
                       "T_wire0": AMBIENT_DEGC},
        },
    ),
}
