"""SmaFinger.fmu through fmpy reproduces the physics core it wraps, for any communication step.
(Misuse, FMU state and instances of every FMU: test_fmu_behaviour.py.)"""

import os
import subprocess

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException

from slave_util import Slave


REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUTPUTS = ("phi", "xi", "sigma", "force")


@pytest.fixture(scope="module")
def finger(dist):
    return os.path.join(dist, "SmaFinger.fmu")


def heating_ramp():
    """23 -> 100 degC over 10 s, then held: crosses the whole austenite transformation."""
    signal = np.array([(0.0, 23.0), (10.0, 100.0), (12.0, 100.0)],
                      dtype=[("time", float), ("T_wire", float)])
    return signal


def core_replay(phi0, t_wire0, steps):
    """The physics core driven directly with the same (h, T_wire) sequence."""
    lines = [f"{float(phi0)!r} {float(t_wire0)!r}"] + [f"{float(h)!r} {float(t)!r}" for h, t in steps]
    out = subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "sma-models", "--example", "finger_replay"],
        input="\n".join(lines) + "\n", capture_output=True, text=True, cwd=REPO, check=True,
    ).stdout
    return np.array([[float(x) for x in line.split()] for line in out.splitlines()])


@pytest.mark.parametrize("step", [1e-4, 1e-3, 1e-2])
def test_open_loop_ramp_matches_the_physics_core(finger, step):
    result = simulate_fmu(finger, stop_time=12.0, output_interval=step, input=heating_ramp(),
                          output=list(OUTPUTS) + ["T_wire"])
    t = result["time"]
    # fmpy applies the input at t_k and records at t_{k+1}: row k+1 holds the input of step k.
    steps = list(zip(np.diff(t), result["T_wire"][1:]))
    core = core_replay(20.0, 23.0, steps)
    assert len(core) == len(t) - 1
    assert result["phi"][-1] < 6.0, "the ramp must lift the finger"
    for column, name in enumerate(OUTPUTS):
        fmu_values = result[name][1:]
        scale = np.max(np.abs(core[:, column]))
        err = np.max(np.abs(fmu_values - core[:, column]) / np.maximum(np.abs(core[:, column]), 1e-6 * scale))
        assert err <= 1e-9, f"{name}: relative difference {err:.2e}"


def test_n_wires_is_a_whole_number_parameter(finger):
    n_wires = {v.name: v for v in read_model_description(finger).modelVariables}["n_wires"]
    assert n_wires.type == "Integer", "a tendon count is declared as a whole number"
    assert (n_wires.min, n_wires.max, n_wires.start) == ("1", "1000", "2")

    def sigma(wires):
        s = Slave(finger, f"n_wires_{wires}")
        try:
            s.fmu.setupExperiment(startTime=0.0)
            s.fmu.setInteger([n_wires.valueReference], [wires])
            s.fmu.enterInitializationMode()
            s.fmu.exitInitializationMode()
            return s.get_real("sigma")[0]
        finally:
            s.close()

    # the same load shared by one wire instead of two: about twice the stress
    assert 1.8 < sigma(1) / sigma(2) < 2.2
    s = Slave(finger, "n_wires_real")
    try:
        with pytest.raises(FMICallException):
            s.fmu.setReal([n_wires.valueReference], [2.5])
    finally:
        s.close()
