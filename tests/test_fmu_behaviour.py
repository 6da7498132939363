"""Every FMU, FMI 2.0 and its FMI 3.0 twin, through fmpy: misuse is answered with an Error
status and a log message (never a crash), the FMU state restores and serializes
bit-identically, damaged states are refused, and instances are independent of each other
and of threads. `slave_util.open_slave` gives the same methods for both standards."""

import math
import os
import re
import threading
import time
from dataclasses import dataclass

import fmpy.fmi1
import pytest
from fmpy.fmi1 import FMICallException

from slave_util import MESSAGES, messages_of, open_slave, run_steps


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
    Profile("SmaPid", "phi", 15.0, 8.0, "sample_period", 0.02, "T_max", 50.0,
            ("T_cmd", "T_ff"), (("phi_ref", 10.0),)),
    Profile("SmaWireThermal", "current", 0.2, 0.1, "d_wire", 2e-4, "h_conv", 150.0,
            ("T_wire", "resistance", "power", "i_wire")),
]


@pytest.fixture(params=PROFILES, ids=lambda p: p.fmu)
def profile(request):
    return request.param


@pytest.fixture(params=["fmi2", "fmi3"])
def path(dist, profile, request):
    """The FMU of `profile` in one standard: dist/<id>.fmu or dist/fmi3/<id>.fmu."""
    directory = dist if request.param == "fmi2" else os.path.join(dist, "fmi3")
    # absolute: fmpy chdirs process-wide while it loads a library, so a relative path read
    # by another thread at that moment would miss (SMA_FMU_DIST=dist)
    return os.path.abspath(os.path.join(directory, f"{profile.fmu}.fmu"))


_names = iter(range(10**6))


def fresh(path, profile, tag, initialize=True):
    """A new instance with a unique name (log messages are looked up by instance name)."""
    s = open_slave(path, f"{profile.fmu}_{tag}_{next(_names)}")
    if initialize:
        s.initialize(**dict(profile.start))
    return s


def assert_error_logged(slave, call, fragment, status=3):
    """`call` raises with `status` (Error; or 2, Discard) and logs a message with `fragment`."""
    before = len(slave.messages())
    with pytest.raises(FMICallException) as err:
        call()
    assert err.value.status == status, f"expected status {status}, got status {err.value.status}"
    new = slave.messages()[before:]
    assert any(fragment.lower() in m.lower() for _, _, m in new), f"no log containing {fragment!r}: {new}"


def test_do_step_before_initialization_is_an_error(path, profile):
    s = fresh(path, profile, "early_step", initialize=False)
    try:
        assert_error_logged(s, lambda: s.do_step(0.0, 1e-3), s.func("DoStep"))
    finally:
        s.close()


def test_get_real_before_initialization_is_an_error(path, profile):
    s = fresh(path, profile, "early_get", initialize=False)
    try:
        assert_error_logged(s, lambda: s.get_real(profile.outputs[0]), s.func("GetReal"))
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
                s.do_step(k * h, h)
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
        assert_error_logged(s, lambda: s.get_real_vrs([987654]), "987654")
    finally:
        s.close()


def test_null_arrays_with_nvr_are_an_error(path, profile):
    s = fresh(path, profile, "null")
    try:
        assert_error_logged(s, s.get_real_null, "null")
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
        assert_error_logged(s, lambda: s.do_step(0.0, h), "step")
    finally:
        s.close()


def test_wrong_guid_fails_to_instantiate(path, profile):
    with pytest.raises(Exception, match="Failed to instantiate"):
        open_slave(path, f"{profile.fmu}_wrong_guid", guid="{00000000-0000-0000-0000-000000000000}")


def test_free_instance_of_null_is_harmless(path, profile):
    s = fresh(path, profile, "free_null", initialize=False)
    try:
        s.free_null()
        s.initialize(**dict(profile.start))
        s.do_step(0.0, 1e-3)
    finally:
        s.close()


def drive(profile, n, value=None):
    return [{profile.input: profile.drive if value is None else value}] + [{}] * (n - 1)


def test_fmu_state_restores_bit_identically(path, profile):
    s = fresh(path, profile, "restore")
    try:
        run_steps(s, drive(profile, 600), 1e-3, profile.outputs)
        state = s.get_state()
        rest = drive(profile, 500, profile.other_drive)
        first = run_steps(s, rest, 1e-3, profile.outputs, t_start=0.6)
        s.set_state(state)
        again = run_steps(s, rest, 1e-3, profile.outputs, t_start=0.6)
        s.free_state(state)
        assert first == again
        assert first[0] != first[-1], "the run must move, or the comparison proves nothing"
    finally:
        s.close()


def test_serialized_state_continues_bit_identically_in_a_fresh_instance(path, profile):
    a = fresh(path, profile, "ser_a")
    b = fresh(path, profile, "ser_b")
    try:
        run_steps(a, drive(profile, 700), 1e-3, profile.outputs)
        state = a.get_state()
        data = a.serialize(state)
        a.free_state(state)
        restored = b.deserialize(data)
        b.set_state(restored)
        b.free_state(restored)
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
        state = a.get_state()
        data = bytearray(a.serialize(state))
        a.free_state(state)
        if damage == "truncated":
            data = data[: len(data) // 2]
        else:
            data[len(data) // 2] ^= 0x01
        assert_error_logged(b, lambda: b.deserialize(bytes(data)), "state")
    finally:
        a.close()
        b.close()


def test_a_freed_fmu_state_is_refused_even_when_its_value_comes_back(path, profile):
    s = fresh(path, profile, "freed_state")
    try:
        run_steps(s, drive(profile, 50), 1e-3, profile.outputs)
        state = s.get_state()
        stale = s.same_handle(state)
        s.free_state(state)
        # A heap allocator hands a freed block out again at once; a handle must never be.
        newer = []
        for _ in range(100):
            newer.append(s.get_state())
            assert newer[-1].value != stale.value, "a freed handle's value was handed out again"
            s.free_state(newer[-1])
        assert_error_logged(s, lambda: s.set_state(stale), "was freed")
    finally:
        s.close()


def test_a_state_of_another_instance_is_refused(path, profile):
    a = fresh(path, profile, "own_a")
    b = fresh(path, profile, "own_b")
    try:
        # fmpy loads each instance's library from its own directory: two copies of the
        # library, whose first states sit in the same slot with the same generation
        own = b.get_state()
        state = a.get_state()
        assert_error_logged(b, lambda: b.set_state(state), "belongs to another instance")
        b.set_state(own)
        a.set_state(state)
        a.free_state(state)
    finally:
        a.close()
        b.close()


def set_debug_logging(slave, on, categories):
    """SetDebugLogging's status (fmpy's wrapper drops it and raises above Warning)."""
    return slave.set_debug_logging(on, categories)


def test_set_debug_logging_switches_only_the_listed_categories(path, profile):
    s = open_slave(path, f"{profile.fmu}_categories_{next(_names)}", logging_on=False)
    try:
        assert set_debug_logging(s, True, ["logEvents"]) == 0
        assert set_debug_logging(s, True, ["logStatusWarning"]) == 0
        s.initialize(**dict(profile.start))
        assert any("initialized" in m for _, c, m in s.messages() if c == "logEvents"), \
            f"logEvents was switched off by enabling another category: {s.messages()}"
    finally:
        s.close()


def test_an_unknown_log_category_is_a_warning_not_an_error(path, profile):
    s = open_slave(path, f"{profile.fmu}_unknown_cat_{next(_names)}", logging_on=False)
    try:
        assert set_debug_logging(s, True, ["logNope", "logEvents"]) == 1
        warned = any(st == 1 and "logNope" in m for st, _, m in s.messages())
        # FMI 2.0 tells it whatever the filter says; FMI 3.0 calls logMessage only in
        # categories that are on (§2.3.1), and logStatusWarning is not, yet
        assert warned == (s.version == 2), s.messages()
        assert set_debug_logging(s, True, ["logNope", "logStatusWarning"]) == 1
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
            s.do_step(0.0, 1e-3)
        assert s.messages()[before:] == []
        assert set_debug_logging(s, True, ["logStatusError"]) == 0
        # the refused step put the instance in Error; DoStep stays refused there
        assert_error_logged(s, lambda: s.do_step(0.0, 1e-3), s.func("DoStep"))
    finally:
        s.close()


@pytest.mark.parametrize("name", ["", "   ", "\t"])
def test_an_empty_or_blank_instance_name_is_refused(path, profile, name):
    before = len(messages_of(name))
    with pytest.raises(Exception, match="Failed to instantiate"):
        open_slave(path, name)
    assert any("instanceName is empty or only whitespace" in m for _, _, m in messages_of(name)[before:])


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
                s.do_step(k * 1e-3, 1e-3)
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


def test_loading_on_two_threads_keeps_the_working_directory(dist, monkeypatch):
    """fmpy changes the process's working directory while it loads a library. Loads that
    overlap (widened here to 50 ms each) must still leave the process where it was, even once
    the first FMU's folder is gone."""

    real = fmpy.fmi1.cdll.LoadLibrary

    def slow(path):
        time.sleep(0.05)
        return real(path)

    monkeypatch.setattr(fmpy.fmi1.cdll, "LoadLibrary", slow)
    path = os.path.abspath(os.path.join(dist, "SmaFinger.fmu"))
    before = os.getcwd()
    slaves = {}

    def load(k):
        slaves[k] = open_slave(path, f"SmaFinger_cwd_{k}_{next(_names)}")

    threads = [threading.Thread(target=load, args=(k,)) for k in range(2)]
    try:
        for th in threads:
            th.start()
            time.sleep(0.01)
        for th in threads:
            th.join()
        for s in slaves.values():
            s.close()
        assert os.getcwd() == before  # raises FileNotFoundError if the folder is gone
    finally:
        # a failure here must not leave the rest of the session in a deleted folder
        os.chdir(before)


@pytest.fixture(params=["fmi2", "fmi3"])
def directory(dist, request):
    return os.path.abspath(dist if request.param == "fmi2" else os.path.join(dist, "fmi3"))


def test_half_set_limits_refuse_only_calculated_reads(directory):
    """SmaPid: T_max = 20 set before T_min is lowered from 23; a read in between."""
    s = open_slave(os.path.join(directory, "SmaPid.fmu"), f"SmaPid_limits_{next(_names)}")
    try:
        s.enter_init(0.0)
        s.set_real(T_max=20.0)
        assert s.get_real("T_max", "T_min") == [20.0, 23.0], "parameters read back as set"
        # Discard: the read changed nothing, the master goes on setting values
        assert_error_logged(s, lambda: s.get_real("T_cmd"),
                            "T_min (23 degC) must be below T_max (20 degC)", status=2)
        s.set_real(T_min=10.0)  # still in initialization mode
        assert 10.0 <= s.get_real("T_cmd")[0] <= 20.0
        s.fmu.exitInitializationMode()
        s.set_real(phi=15.0)
        s.do_step(0.0, 0.1)
        assert 10.0 <= s.get_real("T_cmd")[0] <= 20.0
    finally:
        s.close()


def test_a_new_load_torque_republishes_the_outputs_without_a_step(directory):
    """SmaFinger, quasi-static: fmiSet of the tunable load_torque moves phi at once, to
    what an instance started with that load shows."""
    path = os.path.join(directory, "SmaFinger.fmu")

    def started(tag, **values):
        s = open_slave(path, f"SmaFinger_{tag}_{next(_names)}")
        vr = s.vr("quasi_static")
        s.fmu.setBoolean([vr], [True])
        s.initialize(**values)
        return s

    changed, reference = started("load"), started("load_ref", load_torque=0.002)
    try:
        before = changed.get_real("phi")[0]
        changed.set_real(load_torque=0.002)
        phi = changed.get_real("phi")[0]
        assert phi > before + 0.1, f"the load pulls the link down: {before} -> {phi}"
        assert abs(phi - reference.get_real("phi")[0]) < 1e-9
    finally:
        changed.close()
        reference.close()


def test_a_refused_tunable_is_a_discard_and_the_run_goes_on(directory):
    """SmaPid in Step Mode: T_max = 20 below T_min = 23 is refused by the model. The answer is
    Discard (the standards' "refused, nothing changed, the computation may continue"), the
    value is not stored, and the instance steps and takes values as before."""
    s = open_slave(os.path.join(directory, "SmaPid.fmu"), f"SmaPid_refused_{next(_names)}")
    try:
        s.initialize(phi_ref=10.0)
        s.do_step(0.0, 0.1)
        assert_error_logged(s, lambda: s.set_real(T_max=20.0),
                            "T_min (23 degC) must be below T_max (20 degC)", status=2)
        assert any("previous values kept" in m for _, _, m in s.messages())
        assert s.get_real("T_max") == [120.0]
        s.set_real(phi=15.0)
        s.do_step(0.1, 0.1)
        s.set_real(T_max=100.0)
        assert s.get_real("T_max") == [100.0]
    finally:
        s.close()


def test_a_value_outside_min_max_is_a_discard(path, profile):
    """Both standards name min/max violations as a use of Discard: nothing stored, the
    instance goes on."""
    s = fresh(path, profile, "range")
    try:
        var = next(v for v in s.md.modelVariables
                   if v.causality == "parameter" and v.variability == "tunable"
                   and v.type in ("Real", "Float64") and v.min is not None)
        before = s.get_real(var.name)[0]
        below = float(var.min) - 1.0 - abs(float(var.min))
        assert_error_logged(s, lambda: s.set_real(**{var.name: below}), "below min", status=2)
        assert s.get_real(var.name)[0] == before
        s.set_real(**{profile.input: profile.drive})
        s.do_step(0.0, 1e-3)
    finally:
        s.close()


def test_the_wire_reports_the_current_flowing_after_initialization(dist):
    """SmaWireThermal, current-driven: `i_wire` is the current actually flowing, so right
    after initialization with current = 0.2 A it is 0.2 A, and `power` is i^2 R."""
    for directory in (dist, os.path.join(dist, "fmi3")):
        s = open_slave(os.path.join(directory, "SmaWireThermal.fmu"), f"wire_init_{next(_names)}")
        try:
            s.initialize(current=0.2)
            i_wire, power, resistance = s.get_real("i_wire", "power", "resistance")
            assert i_wire == 0.2, f"FMI {s.version}.0: i_wire = {i_wire}"
            assert power == pytest.approx(0.2 ** 2 * resistance, rel=1e-15)
        finally:
            s.close()


# Words of one standard that a message of the other must not contain (case-sensitive: FMI 2.0
# spells FMUstate, FMI 3.0 FMUState; FMI 3.0's state is InitializationMode, FMI 2.0's
# initializationMode, though FMI 2.0's own fmi2Enter/ExitInitializationMode carry the capital).
FOREIGN = {
    2: re.compile(r"fmi3|Float64|Float32|Int32|instantiationToken|terminateSimulation|"
                  r"lastSuccessfulTime|StepMode|Step Mode|FMUState|"
                  r"(?<!Enter)(?<!Exit)InitializationMode\b(?! ?\()"),
    3: re.compile(r"fmi2|GUID|\bReal\b|\bInteger\b|FMUstate|stepComplete|stepFailed|"
                  r"initializationMode|SetupExperiment|fmuResourceLocation|componentEnvironment"),
}


def foreign_words(version, messages):
    return [(m, FOREIGN[version].findall(m)) for _, _, m in messages if FOREIGN[version].search(m)]


def misuse_battery(s, profile):
    """Every kind of misuse of the suite above, on one instance, in its own standard; each
    refused call is followed by a Reset (allowed after an Error), as a master that goes on."""
    def refused(call, initialized=True):
        if initialized:
            s.initialize(**dict(profile.start))
        with pytest.raises(FMICallException):
            call()
        s.fmu.reset()
    refused(lambda: s.do_step(0.0, 1e-3), initialized=False)
    refused(lambda: s.get_real(profile.outputs[0]), initialized=False)
    other = next(v for v in s.md.modelVariables if v.type in ("Integer", "Int32", "Boolean"))
    refused(lambda: s.get_real_vrs([other.valueReference]))
    refused(lambda: s.get_real_vrs([987654]))
    refused(s.get_real_null)
    refused(lambda: s.set_real(**{profile.input: math.nan}))
    refused(lambda: s.set_real(**{profile.fixed: profile.fixed_value}))
    refused(lambda: s.do_step(0.0, -1.0))
    refused(lambda: s.do_step(5.0, 1e-3))
    state = s.get_state()
    stale = s.same_handle(state)
    s.free_state(state)
    refused(lambda: s.set_state(stale), initialized=False)
    refused(lambda: s.deserialize(b"not a state"), initialized=False)
    set_debug_logging(s, True, ["logNope"])


def test_every_message_names_its_own_standard(path, profile):
    """An FMI 3.0 master reads FMI 3.0's function and type names, an FMI 2.0 master FMI
    2.0's: the misuse battery's messages, then every message any instance of this test
    session logged so far (all modules run before this one), per standard."""
    s = fresh(path, profile, "words", initialize=False)
    try:
        misuse_battery(s, profile)
        own = s.messages()
        assert len(own) >= 12, own
        assert foreign_words(s.version, own) == []
    finally:
        s.close()
    for version in (2, 3):
        logged = [x[1:] for x in MESSAGES if x.standard == version]
        assert foreign_words(version, logged) == []
