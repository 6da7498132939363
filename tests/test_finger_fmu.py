"""SmaFinger.fmu through fmpy: the FMU reproduces the physics core it wraps, answers misuse
with fmi2Error and a message, and its FMU state and instances behave as the standard asks."""

import math
import os
import subprocess
import threading

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException

from slave_util import Slave, run_steps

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


def open_initialized(finger, name, **start):
    s = Slave(finger, name)
    s.initialize(**start)
    return s


def assert_error_logged(slave, call, fragment):
    before = len(slave.messages())
    with pytest.raises(FMICallException) as err:
        call()
    assert err.value.status == 3, f"expected fmi2Error, got status {err.value.status}"
    new = slave.messages()[before:]
    assert any(fragment.lower() in m.lower() for _, _, m in new), f"no log containing {fragment!r}: {new}"


def test_do_step_before_initialization_is_an_error(finger):
    s = Slave(finger, "early_step")
    try:
        assert_error_logged(s, lambda: s.fmu.doStep(0.0, 1e-3), "fmi2DoStep")
    finally:
        s.close()


def test_get_real_before_initialization_is_an_error(finger):
    s = Slave(finger, "early_get")
    try:
        assert_error_logged(s, lambda: s.get_real("phi"), "fmi2GetReal")
    finally:
        s.close()


def test_fixed_parameter_cannot_change_after_initialization(finger):
    s = open_initialized(finger, "fixed_param")
    try:
        assert_error_logged(s, lambda: s.set_real(delay=0.1), "delay")
    finally:
        s.close()


def test_tunable_parameter_changes_mid_run(finger):
    s = open_initialized(finger, "tunable_param")
    try:
        s.fmu.doStep(0.0, 1e-3)
        s.set_real(zeta=1.0)
        s.fmu.doStep(1e-3, 1e-3)
        assert s.get_real("zeta")[0] == 1.0
    finally:
        s.close()


def test_unknown_value_reference_is_an_error(finger):
    s = open_initialized(finger, "unknown_vr")
    try:
        assert_error_logged(s, lambda: s.fmu.getReal([987654]), "987654")
    finally:
        s.close()


def test_null_arrays_with_nvr_are_an_error(finger):
    s = open_initialized(finger, "null_arrays")
    try:
        def call():
            status = s.fmu.fmi2GetReal(s.fmu.component, None, 1, None)
            if status != 0:
                raise FMICallException("fmi2GetReal", status)
        assert_error_logged(s, call, "null")
    finally:
        s.close()


def test_nan_input_is_an_error_and_not_stored(finger):
    s = open_initialized(finger, "nan_input")
    try:
        before = s.get_real("T_wire")[0]
        assert_error_logged(s, lambda: s.set_real(T_wire=math.nan), "T_wire")
        assert s.get_real("T_wire")[0] == before
    finally:
        s.close()


@pytest.mark.parametrize("h", [0.0, -1e-3])
def test_non_positive_step_is_an_error(finger, h):
    s = open_initialized(finger, f"bad_step_{h}")
    try:
        assert_error_logged(s, lambda: s.fmu.doStep(0.0, h), "step")
    finally:
        s.close()


def test_wrong_guid_fails_to_instantiate(finger):
    with pytest.raises(Exception, match="Failed to instantiate"):
        Slave(finger, "wrong_guid", guid="{00000000-0000-0000-0000-000000000000}")


def test_free_instance_of_null_is_harmless(finger):
    s = Slave(finger, "free_null")
    try:
        s.fmu.fmi2FreeInstance(None)
        s.initialize()
        s.fmu.doStep(0.0, 1e-3)
    finally:
        s.close()


def heating_inputs(n, t_hot=91.5):
    return [{"T_wire": t_hot}] + [{}] * (n - 1)


def test_fmu_state_restores_bit_identically(finger):
    s = open_initialized(finger, "state_restore")
    try:
        run_steps(s, heating_inputs(600), 1e-3, OUTPUTS)
        state = s.fmu.getFMUState()
        first = run_steps(s, [{"T_wire": 60.0}] + [{}] * 499, 1e-3, OUTPUTS, t_start=0.6)
        s.fmu.setFMUState(state)
        again = run_steps(s, [{"T_wire": 60.0}] + [{}] * 499, 1e-3, OUTPUTS, t_start=0.6)
        s.fmu.freeFMUState(state)
        assert first == again
    finally:
        s.close()


def test_serialized_state_continues_bit_identically_in_a_fresh_instance(finger):
    a = open_initialized(finger, "serialize_a")
    b = open_initialized(finger, "serialize_b")
    try:
        run_steps(a, heating_inputs(700), 1e-3, OUTPUTS)
        state = a.fmu.getFMUState()
        data = a.fmu.serializeFMUState(state)
        a.fmu.freeFMUState(state)
        restored = b.fmu.deserializeFMUState(data)
        b.fmu.setFMUState(restored)
        b.fmu.freeFMUState(restored)
        rest = [{"T_wire": 70.0}] + [{}] * 799
        assert run_steps(a, rest, 1e-3, OUTPUTS, 0.7) == run_steps(b, rest, 1e-3, OUTPUTS, 0.7)
    finally:
        a.close()
        b.close()


@pytest.mark.parametrize("damage", ["truncated", "altered"])
def test_damaged_serialized_state_is_rejected(finger, damage):
    a = open_initialized(finger, f"damaged_src_{damage}")
    b = open_initialized(finger, f"damaged_dst_{damage}")
    try:
        run_steps(a, heating_inputs(100), 1e-3, OUTPUTS)
        state = a.fmu.getFMUState()
        data = bytearray(a.fmu.serializeFMUState(state))
        a.fmu.freeFMUState(state)
        if damage == "truncated":
            data = data[: len(data) // 2]
        else:
            data[len(data) // 2] ^= 0x01
        assert_error_logged(b, lambda: b.fmu.deserializeFMUState(bytes(data)), "state")
    finally:
        a.close()
        b.close()


def reference_run(finger, name, n=3000):
    s = open_initialized(finger, name)
    try:
        return run_steps(s, heating_inputs(n), 1e-3, OUTPUTS)
    finally:
        s.close()


def test_two_live_instances_do_not_interfere(finger):
    single = reference_run(finger, "single")
    a = open_initialized(finger, "pair_a")
    b = open_initialized(finger, "pair_b")
    try:
        rows_a, rows_b = [], []
        for k, values in enumerate(heating_inputs(3000)):
            for s, rows in ((a, rows_a), (b, rows_b)):
                if values:
                    s.set_real(**values)
                s.fmu.doStep(k * 1e-3, 1e-3)
                rows.append(tuple(s.get_real(*OUTPUTS)))
        assert rows_a == single
        assert rows_b == single
    finally:
        a.close()
        b.close()


def test_instances_on_four_threads_match_a_single_run(finger):
    single = reference_run(finger, "single_threaded")
    results = {}

    def worker(k):
        results[k] = reference_run(finger, f"thread_{k}")

    threads = [threading.Thread(target=worker, args=(k,)) for k in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert [results[k] == single for k in range(4)] == [True] * 4
