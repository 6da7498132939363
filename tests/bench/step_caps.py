"""Wall time of one fmi2DoStep at each FMU's work cap (docs/model.md, "Work per step").

For each case: the largest step just inside the cap (the most work one call may do), and a
step beyond it (refused with fmi2Discard before any work). Prints a Markdown table ready to
paste. Usage: .venv/bin/python tests/bench/step_caps.py [dist-dir]   (default: dist/)
"""

import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import fmi2Discard  # noqa: E402

from slave_util import Slave  # noqa: E402

# (FMU, what, parameters set before initialization, inputs, step inside the cap, step beyond)
CASES = [
    ("SmaFinger", "dynamic, defaults (cap 1e6 substeps of 0.25 ms = 250 s)", {}, {"T_wire": 91.5}, 249.0, 1000.0),
    ("SmaPid", "sample_period = 1 us (cap 1e6 samples = 1 s)", {"sample_period": 1e-6}, {"phi": 15.0}, 0.999, 10.0),
    ("SmaWireThermal", "driver, tau_drive = 1 ms (cap 1e6 substeps of 5 us = 5 s)", {"tau_drive": 1e-3}, {"T_cmd": 80.0}, 4.99, 10.0),
]


def one_call(path, name, params, inputs, h, booleans=()):
    s = Slave(path, name, logging_on=False)
    try:
        for vr_name in booleans:
            s.fmu.setBoolean([s.vr(vr_name)], [True])
        s.initialize(**params)
        s.set_real(**inputs)
        t0 = time.perf_counter()
        try:
            s.fmu.doStep(0.0, h)
            status = "fmi2OK"
        except FMICallException as e:
            status = "fmi2Discard" if e.status == fmi2Discard else f"status {e.status}"
        return time.perf_counter() - t0, status
    finally:
        s.close()


def main():
    dist = sys.argv[1] if len(sys.argv) > 1 else "dist"
    print("| FMU | case | step inside the cap | wall time | step beyond | answer | wall time |")
    print("|---|---|---|---|---|---|---|")
    for fmu, what, params, inputs, inside, beyond in CASES:
        path = os.path.abspath(os.path.join(dist, f"{fmu}.fmu"))
        booleans = ("driver",) if fmu == "SmaWireThermal" else ()
        t_in, s_in = one_call(path, f"{fmu}_in", params, inputs, inside, booleans)
        t_out, s_out = one_call(path, f"{fmu}_out", params, inputs, beyond, booleans)
        assert s_in == "fmi2OK", (fmu, s_in)
        print(f"| {fmu} | {what} | {inside:g} s | {t_in * 1e3:.1f} ms | {beyond:g} s | {s_out} | {t_out * 1e6:.0f} us |")


if __name__ == "__main__":
    main()
