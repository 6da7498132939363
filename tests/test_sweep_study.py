"""sma-sweep study files: every bad input is one error naming its line, before any run; the
sample design is deterministic. Reads model descriptions only; runs no FMU."""

import math
import re
from pathlib import Path

import numpy as np
import pytest

from sma_sweep import design, study
from sweep_util import cli, write_study

GOOD = """
system = "two_fmu"
samples = 20
seed = 5
stop_time = 2.0

[start.finger]
phi0 = 32.0

[vary]
"finger.A_s" = { dist = "uniform", delta = 2.0 }
"finger.E_A" = { dist = "uniform", rel_delta = 0.1 }
"finger.delay" = { dist = "truncnormal", mean = 0.4, sd = 0.1, low = 0.3, high = 0.5 }
"finger.zeta" = { dist = "normal", sd = 0.1 }
"pid.feedforward" = { dist = "list", values = [true, false], weights = [3, 1] }
"pid.phi_ref" = { dist = "grid", values = [10.0, 20.0] }
"pid.T_filter" = { dist = "grid", values = [0.05, 0.1, 0.2] }
"""


def load(tmp_path, dist, body, **kw):
    return study.load(write_study(tmp_path, body, dist), **kw)


def error_of(tmp_path, dist, body):
    with pytest.raises(study.StudyError) as e:
        load(tmp_path, dist, body)
    return str(e.value)


def test_a_good_study_loads_with_every_distribution(tmp_path, dist):
    s = load(tmp_path, dist, GOOD)
    assert [p.dist.kind for p in s.varied] == ["uniform", "uniform", "truncnormal", "normal", "list", "grid", "grid"]
    a_s = s.param("finger.A_s").dist
    assert (a_s.low, a_s.high) == (63.5, 67.5), "delta is taken around the FMU's start 65.5"
    e_a = s.param("finger.E_A").dist
    assert (e_a.low, e_a.high) == pytest.approx((0.9 * 69e9, 1.1 * 69e9))
    assert s.param("finger.zeta").dist.mean == 1.5, "normal without mean: the nominal value"
    # a SmaPid with an internal finger (tracking strategy) starts it where the plant starts;
    # one without such parameters gets none of them
    from fmpy import read_model_description

    pid_vars = {v.name for v in read_model_description(str(dist / "SmaPid.fmu")).modelVariables}
    for name in ("phi0", "T_phi0", "T_wire0"):
        assert (name in s.starts["pid"]) == (name in pid_vars)
        if name in pid_vars:
            assert s.starts["pid"][name] == s.starts["finger"][name]


def test_samples_are_draws_times_grid_and_deterministic(tmp_path, dist):
    s = load(tmp_path, dist, GOOD)
    first, again = design.samples(s), design.samples(s)
    assert len(first) == 20 * 2 * 3
    assert [x.values for x in first] == [x.values for x in again]
    assert [x.id for x in first] == list(range(len(first)))
    # every draw meets every grid point with the same plant
    by_draw = [x for x in first if x.draw == 4]
    assert {(x.values["pid.phi_ref"], x.values["pid.T_filter"]) for x in by_draw} == \
        {(r, f) for r in (10.0, 20.0) for f in (0.05, 0.1, 0.2)}
    assert len({x.values["finger.A_s"] for x in by_draw}) == 1
    delay = np.array([x.values["finger.delay"] for x in first])
    assert delay.min() >= 0.3 and delay.max() <= 0.5
    a_s = np.array([x.values["finger.A_s"] for x in first])
    assert a_s.min() >= 63.5 and a_s.max() <= 67.5 and a_s.std() > 0.5
    assert {x.values["pid.feedforward"] for x in first} == {True, False}
    assert all(type(x.values["pid.feedforward"]) is bool for x in first)
    s.seed = 6
    assert [x.values for x in design.samples(s)] != [x.values for x in first]


def test_samples_override_keeps_the_first_draws(tmp_path, dist):
    s = load(tmp_path, dist, GOOD, samples=5)
    t = load(tmp_path, dist, GOOD)
    assert len(design.samples(s)) == 5 * 6
    assert [x.values for x in design.samples(s)] == [x.values for x in design.samples(t)[:30]]


def test_truncated_normal_follows_its_density(tmp_path, dist):
    s = load(tmp_path, dist, GOOD, samples=4000)
    delay = np.array([x.values["finger.delay"] for x in design.samples(s) if x.grid == 0])
    # N(0.4, 0.1) cut to [0.3, 0.5]: mean 0.4, P(|x - 0.4| < 0.05) = 0.3829 / 0.6827
    assert abs(delay.mean() - 0.4) < 0.005
    assert abs(np.mean(np.abs(delay - 0.4) < 0.05) - 0.3829 / 0.6827) < 0.03


BAD = [
    # (body, line, what the message must say)
    ('samples = 3\n[vary]\n"finger.A_x" = { dist = "uniform", low = 1.0, high = 2.0 }\n',
     4, r"unknown parameter finger\.A_x"),
    ('[vary]\n"hand.A_s" = { dist = "uniform", low = 1.0, high = 2.0 }\n', 3, r"unknown component 'hand'"),
    ('[start.finger]\nphi0 = 30.0\nT_phi0 = "warm"\n', 4, r"T_phi0 is a Real: needs a finite number"),
    ('[vary]\n"pid.feedforward" = { dist = "uniform", low = 0.0, high = 1.0 }\n', 3,
     r"wrong type: a uniform distribution needs a Real variable"),
    ('[vary]\n"pid.feedforward" = { dist = "grid", values = [1, 0] }\n', 3, r"does not fit a Boolean"),
    ('[vary]\n\n"finger.delay" = { dist = "uniform", low = 0.5, high = 0.3 }\n', 4,
     r"impossible distribution: low \(0\.5\) must be below high"),
    ('[vary]\n"finger.zeta" = { dist = "normal", mean = 1.0, sd = -0.1 }\n', 3, r"sd must be > 0"),
    ('[vary]\n"finger.zeta" = { dist = "truncnormal", mean = 1.0, sd = 0.01, low = 5.0, high = 6.0 }\n', 3,
     r"holds no probability"),
    ('[vary]\n"finger.delay" = { dist = "uniform", low = -2.0, high = -1.0 }\n', 3, r"wholly outside"),
    ('[vary]\n"pid.phi_ref" = { dist = "list", values = [] }\n', 3, r"non-empty list"),
    ('[vary]\n"pid.phi_ref" = { dist = "list", values = [10.0, 20.0], weights = [1] }\n', 3, r"weights"),
    ('[vary]\n"pid.phi_ref" = { dist = "gamma", shape = 2 }\n', 3, r"unknown distribution 'gamma'"),
    ('[vary.finger]\nA_s = { dist = "uniform", low = 60.0, hihg = 70.0 }\n', 3, r"unknown key 'hihg'"),
    ('[start.pid]\nphi = 3.0\n', 3, r"pid\.phi is an input the loop connects"),
    ('[start.finger]\nphi = 3.0\n', 3, r"finger\.phi is a output variable"),
    ('stop_time = 2.0005\nstep = 0.001\n', 2, r"not a whole number of communication steps"),
    ('samples = 0\n', 2, r"samples must be > 0"),
    ('samples = 2.5\n', 2, r"samples needs a whole number"),
    ('sistem = "two_fmu"\n', 2, r"unknown key 'sistem'"),
    ('system = "four_fmu"\n', 2, r"unknown system 'four_fmu'"),
    ('samples = 1\nscheme = "newton"\n', 3, r"unknown scheme 'newton'"),
    ('[reference]\nschedule = [[0.0, 10.0], [0.0, 20.0]]\n', 3, r"schedule times must increase"),
    ('[plots]\nmap = ["finger.A_s", "finger.delay"]\n', 3, r"not varied"),
]


@pytest.mark.parametrize("body,line,message", BAD, ids=[b[2][:30] for b in BAD])
def test_bad_input_is_one_error_at_its_line(tmp_path, dist, body, line, message):
    text = error_of(tmp_path, dist, body)
    assert re.search(rf"study\.toml:{line}: ", text), text
    assert re.search(message, text), text
    assert "\n" not in text


def test_missing_fmu_names_the_dist_line(tmp_path):
    path = tmp_path / "study.toml"
    path.write_text('system = "three_fmu"\n\ndist = "no/such/folder"\n')
    with pytest.raises(study.StudyError) as e:
        study.load(path)
    assert re.search(r"study\.toml:3: missing FMU: no/such/folder/SmaPid\.fmu", str(e.value)), str(e.value)


def test_cli_reports_a_bad_study_before_any_run(tmp_path, dist):
    path = write_study(tmp_path, '[vary]\n"finger.A_x" = { dist = "uniform", low = 1.0, high = 2.0 }\n', dist)
    out = tmp_path / "out"
    proc = cli("run", path, "--out", out, "--workers", "1")
    assert proc.returncode == 2
    lines = [x for x in proc.stderr.splitlines() if x.strip()]
    assert lines == [f"error: {path}:3: unknown parameter finger.A_x in [vary]: SmaFinger.fmu has no variable 'A_x'"]
    assert not out.exists(), "nothing ran, nothing was written"


def test_settling_metrics_follow_the_closed_loop_definitions():
    from sma_sweep import metrics

    phi = np.array([32.0, 20.0, 12.0, 9.0, 9.8, 10.2, 10.1])
    m = metrics.compute(phi, np.array([30.0, 80.0, 70.0, 60.0, 65.0, 66.0, 66.0]), 0.5, 10.0, 0, 0.5)
    assert m["settling_time"] == 2.0  # last outside the band at index 3 (9.0): from t = 2.0 on
    assert m["overshoot"] == pytest.approx(1.0)
    assert m["final_error"] == pytest.approx(0.1)
    assert m["max_T_cmd"] == 80.0 and m["success"]
    m = metrics.compute(phi[:4], phi[:4], 0.5, 10.0, 0, 0.5)
    assert math.isnan(m["settling_time"]) and not m["success"]
    m = metrics.compute(phi, phi, 0.5, 10.0, 0, 0.5, max_overshoot=0.5)
    assert not m["success"]


def test_the_shipped_robustness_study_is_valid_apart_from_strategy(tmp_path, dist):
    # `pid.strategy` arrives with the tracking lane's SmaPid; everything else must load now
    text = (Path(__file__).parent.parent / "studies" / "robustness.toml").read_text()
    lines = text.splitlines()
    strategy = [i for i, line in enumerate(lines) if line.startswith('"pid.strategy"')]
    assert len(strategy) == 1
    path = tmp_path / "robustness.toml"
    path.write_text("\n".join(lines[:strategy[0]] + lines[strategy[0] + 1:]) + "\n")
    s = study.load(path, dist=str(dist))
    assert s.samples == 1000 and s.system.name == "two_fmu" and s.stop_time == 20.0
    assert s.scheme == "gauss_seidel" and s.engine == "container"
    assert {p.name: p.dist.kind for p in s.varied} == {
        **{f"finger.{n}": "uniform" for n in ("A_s", "A_f", "M_s", "M_f", "E_A", "E_M", "delay")},
        "pid.phi_ref": "grid"}
    assert (s.param("finger.M_f").dist.low, s.param("finger.M_f").dist.high) == (23.0, 27.0)
    assert s.param("finger.E_M").dist.high == pytest.approx(33e9)
    assert s.param("finger.delay").dist.low == 0.3 and s.plot_map == ("finger.A_s", "finger.delay")


def test_what_travels_to_the_workers_is_plain_data(tmp_path, dist):
    import pickle

    from sma_sweep import bundle, execute, runspec

    s = load(tmp_path, dist, GOOD.replace('system = "two_fmu"', 'system = "two_fmu"\nengine = "fmpy"'))
    files = execute.fmu_files(s)
    assert set(files) == {"pid.fmu", "finger.fmu"} and all(isinstance(b, bytes) for b in files.values())
    spec = runspec.make(s, "fmpy", bundle.key_of(files))
    assert pickle.loads(pickle.dumps(spec)) == spec
    plugin = pickle.loads(pickle.dumps(bundle.FmuBundle(files)))
    assert vars(plugin) == {"files": files, "key": bundle.key_of(files), "name": f"sma-sweep-{bundle.key_of(files)}"}
    # the bundle is what the workers unzip: each FMU into its own folder
    root = bundle.unzip_all(files, str(tmp_path / "worker"))
    assert (tmp_path / "worker" / "finger.fmu" / "modelDescription.xml").is_file()
    assert root == str(tmp_path / "worker")


def test_the_summary_table_prints_each_grid_point_from_summary_json():
    from sma_sweep import table

    def group(point, rate, settling, failed=0):
        return {"point": point, "runs": 10, "success_rate": rate, "failed_runs": failed,
                "metrics": {"settling_time": settling,
                            "overshoot": {"p5": 0.0, "p50": 0.25, "p95": 1.5},
                            "final_error": {"p5": 0.0, "p50": 0.0123, "p95": 0.1},
                            "max_T_cmd": None}}

    summary = {"runs": 20, "draws": 10, "grid_points": 2, "engine": "container",
               "timing": {"workers": 2, "samples_per_s": 12.5, "per_run_s": 0.16},
               "per_grid_point": [
                   group({"pid.strategy": 1, "pid.phi_ref": 10.0}, 0.8,
                         {"p5": 0.5, "p50": 1.25, "p95": 3.4}),
                   group({"pid.strategy": 0, "pid.phi_ref": 20.0}, 0.0, None, failed=3)]}
    lines = table.markdown(summary).splitlines()
    assert lines[0] == ("20 runs (10 draws x 2 grid points), engine container, 2 workers: "
                        "12.50 samples/s, 160.0 ms per run")
    assert lines[2] == table.HEADER and lines[3] == table.RULE
    assert lines[4] == ("| pid.strategy = 1, pid.phi_ref = 10 | 10 | 80.0% | 0.5 / 1.25 / 3.4 "
                        "| 0.25 / 1.5 | 0.012 | 0 |")
    assert lines[5] == ("| pid.strategy = 0, pid.phi_ref = 20 | 10 | 0.0% | - / - / - "
                        "| 0.25 / 1.5 | 0.012 | 3 |")
