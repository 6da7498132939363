"""The project's co-simulation systems on Ecos (ecospy 0.7.2).

Same call as `fmpy_master.simulate`, same result: a structured array with a `time` column
and one `<component>.<variable>` column per recorded pair, one row per communication point.
Needs the Debian package libtbb12 (ecos steps the FMUs in parallel with TBB).

Stepping scheme (Ecos' `simulation` and `fixed_step_algorithm`, read in its source and
checked against fmpy_master on two small test FMUs):
- Jacobi. Every FMU steps from t to t + h with the inputs it was given at t; after all steps,
  outputs are copied along the connections and set on the inputs right away, so an input
  lags its source by one step, as in fmpy_master.
- Initialization (call order traced with a logging test FMU): SetupExperiment(t0 = 0, no stop
  time) and EnterInitializationMode, then the start values (an Ecos parameter set, so they
  are set in initialization mode only, never in the Instantiated state), then
  N = number of FMUs passes of "set, get, transfer"; ExitInitializationMode, get outputs,
  transfer, set inputs.
- First row (t = 0): values read after initialization, before the first step. Row k: outputs
  after the k-th step; inputs as held during the k-th step. Ecos sets the next step's inputs
  right after a step, so a raw read would show those instead; input columns are therefore
  taken one read earlier, which makes them mean the same as in libcosim_master (and in
  fmpy_master from row 1 on; fmpy_master's row 0 shows inputs from its single
  initialization pass, before ExitInitializationMode).
- Ecos keeps time as a float sum t += h and passes a constant h, so after many steps the
  doStep time drifts by some ULP from the k·h that fmpy_master passes. The `time` column is
  k·step_size, as in fmpy_master.
- FMU log messages go to Ecos' own log (stdout), not to a callback; passing any `logger`
  sets Ecos' log level to "info" instead of "warn".

Failures (observed with small test FMUs):
- Ecos crashes the process (SIGSEGV) when an FMU fails to instantiate, like libcosim;
  `simulate_in_subprocess` runs this file as a script in a child process instead.
- Ecos ignores an fmi2Error returned by doStep, and does not show the FMU's log message
  either: that FMU's outputs freeze and the run "succeeds". Use this master only to cross-check
  a run that fmpy_master or libcosim_master completed cleanly; both of those raise.
"""

import os
import sys

import numpy as np
from fmpy import read_model_description

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from cosim.libcosim_master import main, run_in_subprocess
else:
    from .libcosim_master import main, run_in_subprocess

from ecospy import EcosLib, EcosSimulationStructure
from ecospy.EcosParameterSet import EcosParameterSet
from ecospy.EcosSimulation import EcosSimulation

START_VALUES = "start_values"


def simulate(components, connections, stop_time, step_size, record, logger=None):
    """Runs the system from 0 to `stop_time` with a fixed communication step (s)."""
    EcosLib.set_log_level("info" if logger is not None else "warn")
    n_steps = int(round(stop_time / step_size))
    types = {c.name: _variable_types(c.fmu_path) for c in components}
    with EcosSimulationStructure() as structure:
        for c in components:
            structure.add_model(c.name, os.path.abspath(c.fmu_path))
        _connect(structure, types, connections)
        with _start_values(types, components) as parameters:
            structure.add_parameter_set(START_VALUES, parameters)
        with EcosSimulation(structure=structure, step_size=step_size) as sim:
            if not sim.init(0.0, START_VALUES):
                raise RuntimeError(f"Ecos initialization failed: {EcosLib.get_last_error()}")
            rows = [_sample(sim, types, record, 0.0)]
            for k in range(n_steps):
                sim.step(1)
                rows.append(_sample(sim, types, record, (k + 1) * step_size))
            sim.terminate()
    dtype = [("time", float)] + [(f"{c}.{v}", float) for c, v in record]
    return _inputs_as_held(np.array(rows, dtype=dtype), types, record)


def _inputs_as_held(result, types, record):
    """Shifts input columns by one row: the value read after step k is the one held during
    step k + 1 (nothing touches it in between)."""
    for c, v in record:
        if _is_input(types, c, v):
            column = result[f"{c}.{v}"]
            column[1:] = column[:-1].copy()
    return result


# FMI 3.0 type names as the FMI 2.0 ones Ecos' connection and parameter calls are named by
# (its FMI 3.0 support runs the same calls on Float64/Int32/Boolean variables).
_FMI3_AS_FMI2 = {"Float64": "Real", "Int32": "Integer"}


def _variable_types(fmu_path):
    """name -> (FMI type, causality), e.g. ("Real", "input")."""
    md = read_model_description(fmu_path)
    return {v.name: (_FMI3_AS_FMI2.get(v.type, v.type), v.causality) for v in md.modelVariables}


def _identifier(component, variable):
    return f"{component}::{variable}"


def _type_of(types, component, variable):
    if variable not in types[component]:
        raise KeyError(f"{component} has no variable {variable!r}")
    return types[component][variable][0]


def _is_input(types, component, variable):
    return types[component][variable][1] == "input"


def _connect(structure, types, connections):
    connectors = {
        "Real": structure.make_real_connection,
        "Integer": structure.make_int_connection,
        "Enumeration": structure.make_int_connection,
        "Boolean": structure.make_bool_connection,
    }
    for c in connections:
        src_type = _type_of(types, c.src, c.src_var)
        dst_type = _type_of(types, c.dst, c.dst_var)
        if src_type != dst_type or src_type not in connectors:
            raise TypeError(f"cannot connect {c.src}.{c.src_var} ({src_type}) to "
                            f"{c.dst}.{c.dst_var} ({dst_type})")
        connectors[src_type](_identifier(c.src, c.src_var), _identifier(c.dst, c.dst_var))


def _start_values(types, components):
    """An Ecos parameter set with every start value, typed by the model description (a
    Python 32 for a Real parameter must still be set as a Real)."""
    parameters = EcosParameterSet()
    for c in components:
        for name, value in c.start_values.items():
            kind, key = _type_of(types, c.name, name), _identifier(c.name, name)
            if kind == "Real":
                parameters.add_real(key, float(value))
            elif kind in ("Integer", "Enumeration"):
                parameters.add_int(key, int(value))
            elif kind == "Boolean":
                parameters.add_bool(key, bool(value))
            else:
                parameters.add_string(key, str(value))
    return parameters


def _sample(sim, types, record, t):
    return tuple([t] + [_get(sim, types, c, v) for c, v in record])


def _get(sim, types, component, variable):
    kind, key = _type_of(types, component, variable), _identifier(component, variable)
    if kind == "Real":
        return sim.get_real(key)
    if kind == "Boolean":
        return float(sim.get_bool(key))
    return float(sim.get_integer(key))


def simulate_in_subprocess(components, connections, stop_time, step_size, record, timeout=None):
    """`simulate` in a child Python process, so an Ecos crash cannot take this one down."""
    return run_in_subprocess(__file__, components, connections, stop_time, step_size, record,
                             timeout)


if __name__ == "__main__":
    main(simulate, sys.argv)
