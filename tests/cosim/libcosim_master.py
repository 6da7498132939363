"""The project's co-simulation systems on OSP libcosim (libcosimpy 0.0.6, libcosim 0.11.2).

Same call as `fmpy_master.simulate`, same result: a structured array with a `time` column
and one `<component>.<variable>` column per recorded pair, one row per communication point.

Stepping scheme (libcosim's fixed-step algorithm, read in its source and checked against
fmpy_master on two small test FMUs):
- Jacobi. Every FMU steps from t to t + h with the inputs it was given at t; outputs are read
  after all steps finished and copied to the connected inputs, which the FMUs receive just
  before their next doStep. So an input lags its source by one step, as in fmpy_master.
- Initialization (call order traced with a logging test FMU): start values are set in the
  Instantiated state, then SetupExperiment(t0 = 0, no stop time) and
  EnterInitializationMode, then the start values once more; inside initialization mode
  libcosim makes N = number of FMUs passes of "set inputs, get outputs, transfer"
  (fmpy_master makes one), then ExitInitializationMode, get outputs, transfer.
  With N passes, an output that depends on another FMU's output through a chain of up to
  N FMUs is already consistent at t = 0.
- First row (t = 0): values recorded right after initialization, before the first step
  (libcosim's time-series observer, step 0). Row k: values after the k-th step.
- Time is an integer count of nanoseconds, so the step size must be a whole number of ns.
  doStep gets t = k·h without drift, and h as the difference of two converted time points,
  which can be an ULP off (observed: 0.0099999999999999985 for 0.01). The `time` column
  is k·step_size, as in fmpy_master.
- FMU log messages go to libcosim's console log (stderr), not to a callback: errors only by
  default, everything from INFO up when any `logger` is passed. A doStep error stops the run
  with a RuntimeError that carries the FMU's last message (observed).

libcosim crashes the whole process (SIGSEGV) when an FMU fails to instantiate. Use
`simulate_in_subprocess`, which runs this file as a script (`python libcosim_master.py
spec.json result.npy`) and turns a crash into a RuntimeError.
"""

import json
import os
import signal
import subprocess
import sys
import tempfile
from ctypes import POINTER, c_double, c_int, c_int64, c_size_t, c_uint32

import numpy as np

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from cosim.fmpy_master import Component, Connection
else:
    from .fmpy_master import Component, Connection

from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave
from libcosimpy._internal import get_last_error_message, libcosimc, wrap_function

NANOSECONDS = 1_000_000_000


def simulate(components, connections, stop_time, step_size, record, logger=None):
    """Runs the system from 0 to `stop_time` with a fixed communication step (s)."""
    log_output_level(CosimLogLevel.INFO if logger is not None else CosimLogLevel.ERROR)
    n_steps = int(round(stop_time / step_size))
    execution = CosimExecution.from_step_size(step_size=_nanoseconds(step_size))
    slaves = _add_slaves(execution, components)
    _apply_start_values(execution, slaves, components)
    _connect(execution, slaves, connections)
    observer = _observe(execution, slaves, record, n_steps + 1)
    if not execution.step(n_steps):
        raise RuntimeError(f"libcosim step failed: {get_last_error_message()}")
    columns = [_samples(observer, slaves[c], v, n_steps) for c, v in record]
    times = np.arange(n_steps + 1) * step_size
    dtype = [("time", float)] + [(f"{c}.{v}", float) for c, v in record]
    return np.array(list(zip(times, *columns)), dtype=dtype)


class _Slave:
    """An FMU added to the execution: its index and its variables (name -> (vr, type))."""

    def __init__(self, execution, component):
        # libcosimpy passes a NULL slave on to libcosim, which then crashes: refuse early.
        if not os.path.isfile(component.fmu_path):
            raise FileNotFoundError(component.fmu_path)
        # Kept alive for the execution's lifetime (libcosimpy frees it on deletion).
        self.handle = CosimLocalSlave(
            fmu_path=os.path.abspath(component.fmu_path), instance_name=component.name
        )
        if not self.handle.ptr():
            raise RuntimeError(f"cannot load {component.fmu_path}: {get_last_error_message()}")
        self.index = execution.add_local_slave(local_slave=self.handle)
        if self.index < 0:
            raise RuntimeError(f"cannot load {component.fmu_path}: {get_last_error_message()}")
        self.name = component.name
        self.variables = {
            v.name.decode(): (v.reference, CosimVariableType(v.type))
            for v in execution.slave_variables(self.index)
        }

    def variable(self, name):
        if name not in self.variables:
            raise KeyError(f"{self.name} has no variable {name!r}")
        return self.variables[name]


def _nanoseconds(seconds):
    ns = round(seconds * NANOSECONDS)
    if ns <= 0 or abs(ns - seconds * NANOSECONDS) > 1e-6 * max(1, ns):
        raise ValueError(f"step size {seconds} s is not a whole number of nanoseconds")
    return ns


def _add_slaves(execution, components):
    return {c.name: _Slave(execution, c) for c in components}


def _apply_start_values(execution, slaves, components):
    setters = {
        CosimVariableType.REAL: lambda i, vr, x: execution.real_initial_value(i, vr, float(x)),
        CosimVariableType.INTEGER: lambda i, vr, x: execution.integer_initial_value(i, vr, int(x)),
        CosimVariableType.BOOLEAN: lambda i, vr, x: execution.boolean_initial_value(i, vr, bool(x)),
    }
    for c in components:
        slave = slaves[c.name]
        for name, value in c.start_values.items():
            vr, kind = slave.variable(name)
            if kind not in setters or not setters[kind](slave.index, vr, value):
                raise RuntimeError(
                    f"cannot set start value {c.name}.{name} = {value!r}: {get_last_error_message()}"
                )


def _connect(execution, slaves, connections):
    connectors = {
        CosimVariableType.REAL: execution.connect_real_variables,
        CosimVariableType.INTEGER: execution.connect_integer_variables,
        CosimVariableType.BOOLEAN: execution.connect_boolean_variables,
    }
    for c in connections:
        src, dst = slaves[c.src], slaves[c.dst]
        (src_vr, src_type), (dst_vr, dst_type) = src.variable(c.src_var), dst.variable(c.dst_var)
        if src_type != dst_type or src_type not in connectors:
            raise TypeError(f"cannot connect {c.src}.{c.src_var} ({src_type}) to "
                            f"{c.dst}.{c.dst_var} ({dst_type})")
        if connectors[src_type](src.index, src_vr, dst.index, dst_vr) != 0:
            raise RuntimeError(f"cannot connect {c}: {get_last_error_message()}")


def _observe(execution, slaves, record, samples):
    # The unbuffered variant keeps only the last 10000 samples (observed), so size it.
    observer = CosimObserver.create_time_series(buffer_size=samples)
    if not execution.add_observer(observer=observer):
        raise RuntimeError(f"cannot add observer: {get_last_error_message()}")
    for component, name in record:
        slave = slaves[component]
        vr, kind = slave.variable(name)
        if kind not in (CosimVariableType.REAL, CosimVariableType.INTEGER):
            raise TypeError(f"libcosim records only Real and Integer, not {component}.{name}")
        if not observer.start_time_series(slave.index, vr, kind):
            raise RuntimeError(f"cannot observe {component}.{name}: {get_last_error_message()}")
    return observer


def _samples(observer, slave, name, n_steps):
    """Steps 0..n_steps of one variable, as floats.

    Calls libcosimc directly: libcosimpy's wrapper trims every sample whose step number is
    0, which would drop the last sample once step 0 is included.
    """
    vr, kind = slave.variable(name)
    count = n_steps + 1
    c_type = c_double if kind == CosimVariableType.REAL else c_int
    funcname = ("cosim_observer_slave_get_real_samples" if kind == CosimVariableType.REAL
                else "cosim_observer_slave_get_integer_samples")
    values, steps, times = (c_type * count)(), (c_int64 * count)(), (c_int64 * count)()
    get = wrap_function(
        lib=libcosimc(),
        funcname=funcname,
        argtypes=[POINTER(CosimObserver), c_int, c_uint32, c_int64, c_size_t,
                  c_type * count, c_int64 * count, c_int64 * count],
        restype=c_int64,
    )
    got = get(observer.ptr(), slave.index, vr, 0, count, values, steps, times)
    if got != count or list(steps) != list(range(count)):
        raise RuntimeError(f"{slave.name}.{name}: got {got} of {count} samples "
                           f"({get_last_error_message()})")
    return np.array(values[:], dtype=float)


def simulate_in_subprocess(components, connections, stop_time, step_size, record, timeout=None):
    """`simulate` in a child Python process, so a libcosim crash cannot take this one down."""
    return run_in_subprocess(__file__, components, connections, stop_time, step_size, record,
                             timeout)


def run_in_subprocess(script, components, connections, stop_time, step_size, record,
                      timeout=None):
    """Runs `python script SPEC.json RESULT.npy` (a master whose `__main__` calls `main`) and
    returns its result; a crash or a Python error in the child raises RuntimeError."""
    with tempfile.TemporaryDirectory(prefix="cosim-") as tmp:
        spec_path, out_path = os.path.join(tmp, "spec.json"), os.path.join(tmp, "result.npy")
        with open(spec_path, "w") as f:
            json.dump(_spec(components, connections, stop_time, step_size, record), f)
        proc = subprocess.run([sys.executable, os.path.abspath(script), spec_path, out_path],
                              capture_output=True, text=True, timeout=timeout)
        if proc.returncode != 0:
            raise RuntimeError(f"{os.path.basename(script)} {_describe(proc.returncode)}:\n"
                               f"{proc.stderr[-4000:]}")
        return np.load(out_path, allow_pickle=False)


def _spec(components, connections, stop_time, step_size, record):
    return {
        "components": [{"name": c.name, "fmu_path": os.path.abspath(c.fmu_path),
                        "start_values": dict(c.start_values)} for c in components],
        "connections": [[c.src, c.src_var, c.dst, c.dst_var] for c in connections],
        "stop_time": stop_time,
        "step_size": step_size,
        "record": [list(r) for r in record],
    }


def _describe(returncode):
    if returncode < 0:
        return f"killed by {signal.Signals(-returncode).name}"
    return f"exited with status {returncode}"


def main(simulate_fn, argv):
    """The child side of `run_in_subprocess`: argv = [script, SPEC.json, RESULT.npy]."""
    if len(argv) != 3:
        sys.exit(f"usage: {os.path.basename(argv[0])} SPEC.json RESULT.npy")
    with open(argv[1]) as f:
        spec = json.load(f)
    components = [Component(c["name"], c["fmu_path"], c["start_values"])
                  for c in spec["components"]]
    connections = [Connection(*c) for c in spec["connections"]]
    record = [tuple(r) for r in spec["record"]]
    result = simulate_fn(components, connections, spec["stop_time"], spec["step_size"], record)
    np.save(argv[2], result, allow_pickle=False)


if __name__ == "__main__":
    main(simulate, sys.argv)
