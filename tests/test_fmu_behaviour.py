"""Every FMU through fmpy: misuse is answered with fmi2Error and a log message (never a
crash), the FMU state restores and serializes bit-identically, damaged states are refused,
and instances are independent of each other and of threads."""

import math
import os
import shutil
import threading
from dataclasses import dataclass

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2FMUstate, fmi2String, fmi2True, fmi2False

from slave_util import CALLBACKS, Slave, messages_of, run_steps


@dataclass(frozen=True)
class Profile:
    """What each FMU offers the generic tests: an input with two values to drive it, a fixed
    and a tunable parameter with a legal new value, the outputs to compare, start values."""

    fmu: str
    input: str
    drive: float
    other_drive: float
    fixed: str
    fixed_value: float
    tunable: str
    tunable_value: float
    outputs: tuple
    start: tuple = ()


PROFILES = [
    Profile("SmaFinger", "T_wire", 91.5, 60.0, "delay", 0.1, "zeta", 1.0,
            ("phi", "xi", "sigma", "force")),
    Profile("SmaPid", "phi", 15.0, 8.0, "sample_period", 0.02, "settle", 0.05,
            ("T_cmd", "T_ff"), (("phi_ref", 10.0),)),
    Profile("SmaWireThermal", "current", 0.2, 0.1, "d_wire", 2e-4, "h_conv", 150.0,
            ("T_wire", "resistance", "power", "i_wire")),
]


@pytest.fixture(params=PROFILES, ids=lambda p: p.fmu)
def profile(request):
    return request.param


@pytest.fixture
def path(dist, profile):
    return os.path.join(dist, f"{profile.fmu}.fmu")


_names = iter(range(10**6))


def fresh(path, profile, tag, initialize=True):
    """A new instance with a unique name (log messages are looked up by instance name)."""
    s = Slave(path, f"{profile.fmu}_{tag}_{next(_names)}")
    if initialize:
        s.initialize(**dict(profile.start))
    return s


def assert_error_logged(slave, call, fragment):
    before = len(slave.messages())
    with pytest.raises(FMICallException) as err:
        call()
    assert err.value.status == 3, f"expected fmi2Error, got status {err.value.status}"
    new = slave.messages()[before:]
    assert any(fragment.lower() in m.lower() for _, _, m in new), f"no log containing {fragment!r}: {new}"


def test_do_step_before_initialization_is_an_error(path, profile):
    s = fresh(path, profile, "early_step", initialize=False)
    try:
        assert_error_logged(s, lambda: s.fmu.doStep(0.0, 1e-3), "fmi2DoStep")
    finally:
        s.close()


def test_get_real_before_initialization_is_an_error(path, profile):
    s = fresh(path, profile, "early_get", initialize=False)
    try:
        assert_error_logged(s, lambda: s.get_real(profile.outputs[0]), "fmi2GetReal")
    finally:
        s.close()


def test_fixed_parameter_cannot_change_after_initialization(path, profile):
    s = fresh(path, profile, "fixed")
    try:
        assert_error_logged(s, lambda: s.set_real(**{profile.fixed: profile.fixed_value}), profile.fixed)
    finally:
        s.close()


def test_tunable_parameter_changes_mid_run(path, profile):
    """A tunable set mid-run is read back AND changes the response: two instances driven
    alike give identical outputs until one of them gets the new value, and part after."""
    changed = fresh(path, profile, "tunable")
    reference = fresh(path, profile, "tunable_ref")
    # The finger's delay is 0.4 s and it settles within ~0.3 s after: change zeta as it
    # starts to move, and compare the whole response after the change.
    h, n, switch = 0.01, 100, 40
    first = profile.outputs[0]
    try:
        for s in (changed, reference):
            s.set_real(**{profile.input: profile.drive})
        gaps = []
        for k in range(n):
            if k == switch:
                changed.set_real(**{profile.tunable: profile.tunable_value})
            for s in (changed, reference):
                s.fmu.doStep(k * h, h)
            a, b = changed.get_real(first)[0], reference.get_real(first)[0]
            gaps.append(abs(a - b) / max(1.0, abs(b)))
        assert changed.get_real(profile.tunable)[0] == profile.tunable_value
        assert reference.get_real(profile.tunable)[0] != profile.tunable_value
        assert max(gaps[:switch]) == 0.0, "identical until the change"
        assert max(gaps[switch:]) > 1e-6, f"{first}: the new {profile.tunable} had no effect"
    finally:
        changed.close()
        reference.close()


def test_unknown_value_reference_is_an_error(path, profile):
    s = fresh(path, profile, "unknown_vr")
    try:
        assert_error_logged(s, lambda: s.fmu.getReal([987654]), "987654")
    finally:
        s.close()


def test_null_arrays_with_nvr_are_an_error(path, profile):
    s = fresh(path, profile, "null")
    try:
        def call():
            status = s.fmu.fmi2GetReal(s.fmu.component, None, 1, None)
            if status != 0:
                raise FMICallException("fmi2GetReal", status)
        assert_error_logged(s, call, "null")
    finally:
        s.close()


def test_nan_input_is_an_error_and_not_stored(path, profile):
    s = fresh(path, profile, "nan")
    try:
        before = s.get_real(profile.input)[0]
        assert_error_logged(s, lambda: s.set_real(**{profile.input: math.nan}), profile.input)
        assert s.get_real(profile.input)[0] == before
    finally:
        s.close()


@pytest.mark.parametrize("h", [0.0, -1e-3])
def test_non_positive_step_is_an_error(path, profile, h):
    s = fresh(path, profile, "bad_step")
    try:
        assert_error_logged(s, lambda: s.fmu.doStep(0.0, h), "step")
    finally:
        s.close()


def test_wrong_guid_fails_to_instantiate(path, profile):
    with pytest.raises(Exception, match="Failed to instantiate"):
        Slave(path, f"{profile.fmu}_wrong_guid", guid="{00000000-0000-0000-0000-000000000000}")


def test_free_instance_of_null_is_harmless(path, profile):
    s = fresh(path, profile, "free_null", initialize=False)
    try:
        s.fmu.fmi2FreeInstance(None)
        s.initialize(**dict(profile.start))
        s.fmu.doStep(0.0, 1e-3)
    finally:
        s.close()


def drive(profile, n, value=None):
    return [{profile.input: profile.drive if value is None else value}] + [{}] * (n - 1)


def test_fmu_state_restores_bit_identically(path, profile):
    s = fresh(path, profile, "restore")
    try:
        run_steps(s, drive(profile, 600), 1e-3, profile.outputs)
        state = s.fmu.getFMUState()
        rest = drive(profile, 500, profile.other_drive)
        first = run_steps(s, rest, 1e-3, profile.outputs, t_start=0.6)
        s.fmu.setFMUState(state)
        again = run_steps(s, rest, 1e-3, profile.outputs, t_start=0.6)
        s.fmu.freeFMUState(state)
        assert first == again
        assert first[0] != first[-1], "the run must move, or the comparison proves nothing"
    finally:
        s.close()


def test_serialized_state_continues_bit_identically_in_a_fresh_instance(path, profile):
    a = fresh(path, profile, "ser_a")
    b = fresh(path, profile, "ser_b")
    try:
        run_steps(a, drive(profile, 700), 1e-3, profile.outputs)
        state = a.fmu.getFMUState()
        data = a.fmu.serializeFMUState(state)
        a.fmu.freeFMUState(state)
        restored = b.fmu.deserializeFMUState(data)
        b.fmu.setFMUState(restored)
        b.fmu.freeFMUState(restored)
        rest = drive(profile, 800, profile.other_drive)
        assert run_steps(a, rest, 1e-3, profile.outputs, 0.7) == run_steps(b, rest, 1e-3, profile.outputs, 0.7)
    finally:
        a.close()
        b.close()


@pytest.mark.parametrize("damage", ["truncated", "altered"])
def test_damaged_serialized_state_is_rejected(path, profile, damage):
    a = fresh(path, profile, "dmg_src")
    b = fresh(path, profile, "dmg_dst")
    try:
        run_steps(a, drive(profile, 100), 1e-3, profile.outputs)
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


def test_a_freed_fmu_state_is_refused_even_when_its_value_comes_back(path, profile):
    s = fresh(path, profile, "freed_state")
    try:
        run_steps(s, drive(profile, 50), 1e-3, profile.outputs)
        state = s.fmu.getFMUState()
        stale = fmi2FMUstate(state.value)
        s.fmu.freeFMUState(state)
        # A heap allocator hands a freed block out again at once; a handle must never be.
        newer = []
        for _ in range(100):
            newer.append(s.fmu.getFMUState())
            assert newer[-1].value != stale.value, "a freed handle's value was handed out again"
            s.fmu.freeFMUState(newer[-1])
        assert_error_logged(s, lambda: s.fmu.setFMUState(stale), "was freed")
    finally:
        s.close()


def test_a_state_of_another_instance_is_refused(path, profile):
    a = fresh(path, profile, "own_a")
    b = fresh(path, profile, "own_b")
    try:
        # fmpy loads each instance's library from its own directory: two copies of the
        # library, whose first states sit in the same slot with the same generation
        own = b.fmu.getFMUState()
        state = a.fmu.getFMUState()
        assert_error_logged(b, lambda: b.fmu.setFMUState(state), "belongs to another instance")
        b.fmu.setFMUState(own)
        a.fmu.setFMUState(state)
        a.fmu.freeFMUState(state)
    finally:
        a.close()
        b.close()


def set_debug_logging(slave, on, categories):
    """fmi2SetDebugLogging's status (fmpy's wrapper drops it and raises above Warning)."""
    names = (fmi2String * len(categories))(*[c.encode() for c in categories])
    return slave.fmu.fmi2SetDebugLogging(slave.fmu.component, fmi2True if on else fmi2False,
                                         len(categories), names)


def test_set_debug_logging_switches_only_the_listed_categories(path, profile):
    s = Slave(path, f"{profile.fmu}_categories_{next(_names)}", logging_on=False)
    try:
        assert set_debug_logging(s, True, ["logEvents"]) == 0
        assert set_debug_logging(s, True, ["logStatusWarning"]) == 0
        s.initialize(**dict(profile.start))
        assert any("initialized" in m for _, c, m in s.messages() if c == "logEvents"), \
            f"logEvents was switched off by enabling another category: {s.messages()}"
    finally:
        s.close()


def test_an_unknown_log_category_is_a_warning_not_an_error(path, profile):
    s = Slave(path, f"{profile.fmu}_unknown_cat_{next(_names)}", logging_on=False)
    try:
        assert set_debug_logging(s, True, ["logNope", "logEvents"]) == 1
        assert any(st == 1 and "logNope" in m for st, _, m in s.messages()), s.messages()
        s.initialize(**dict(profile.start))  # still usable
        assert any("initialized" in m for _, c, m in s.messages() if c == "logEvents")
    finally:
        s.close()


def test_log_status_error_can_be_switched_off(path, profile):
    s = fresh(path, profile, "errors_off", initialize=False)
    try:
        assert set_debug_logging(s, False, ["logStatusError"]) == 0
        before = len(s.messages())
        with pytest.raises(FMICallException):
            s.fmu.doStep(0.0, 1e-3)
        assert s.messages()[before:] == []
        assert set_debug_logging(s, True, ["logStatusError"]) == 0
        assert_error_logged(s, lambda: s.fmu.doStep(0.0, 1e-3), "fmi2DoStep")
    finally:
        s.close()


@pytest.mark.parametrize("name", ["", "   ", "\t"])
def test_an_empty_or_blank_instance_name_is_refused(path, profile, name):
    md = read_model_description(path)
    unzip_dir = extract(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip_dir,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    try:
        before = len(messages_of(name))
        with pytest.raises(Exception, match="Failed to instantiate"):
            fmu.instantiate(callbacks=CALLBACKS)
        assert any("instanceName is empty or only whitespace" in m for _, _, m in messages_of(name)[before:])
    finally:
        fmu.freeLibrary()
        shutil.rmtree(unzip_dir, ignore_errors=True)


def reference_run(path, profile, tag, n=3000):
    s = fresh(path, profile, tag)
    try:
        return run_steps(s, drive(profile, n), 1e-3, profile.outputs)
    finally:
        s.close()


def test_two_live_instances_do_not_interfere(path, profile):
    single = reference_run(path, profile, "single")
    a = fresh(path, profile, "pair_a")
    b = fresh(path, profile, "pair_b")
    try:
        rows_a, rows_b = [], []
        for k, values in enumerate(drive(profile, 3000)):
            for s, rows in ((a, rows_a), (b, rows_b)):
                if values:
                    s.set_real(**values)
                s.fmu.doStep(k * 1e-3, 1e-3)
                rows.append(tuple(s.get_real(*profile.outputs)))
        assert rows_a == single
        assert rows_b == single
    finally:
        a.close()
        b.close()


def test_instances_on_four_threads_match_a_single_run(path, profile):
    single = reference_run(path, profile, "single_threaded")
    results = {}

    def worker(k):
        results[k] = reference_run(path, profile, f"thread_{k}")

    threads = [threading.Thread(target=worker, args=(k,)) for k in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert [results[k] == single for k in range(4)] == [True] * 4
