"""The fixed-step Jacobi master of fmpy_master.py, for FMI 3.0 FMUs (fmpy's FMU3Slave).

Same scheme and call order as the FMI 2.0 master, so an FMI 3.0 system and its FMI 2.0
twin can be compared number for number: start values before and after entering
initialization mode, one routing pass per component, then per step: route, step all,
sample. FMI 3.0 merges SetupExperiment into EnterInitializationMode and types variables
as Float64/Int32/Boolean.
"""

import shutil

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave

from .fmpy_master import Component, Connection  # noqa: F401  (the same system description)

# Messages the FMUs logged: (instance, status, category, text).
MESSAGES = []


class _Live3:
    """An instantiated FMI 3.0 FMU and its variables by name."""

    def __init__(self, component, logging):
        self.name = component.name
        self.unzip_dir = extract(component.fmu_path)
        md = read_model_description(component.fmu_path)
        self.variables = {v.name: v for v in md.modelVariables}
        self.slave = FMU3Slave(
            guid=md.guid,
            unzipDirectory=self.unzip_dir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=component.name,
        )
        name = component.name

        def log_message(env, status, category, message):
            MESSAGES.append((name, status, (category or b"").decode(), (message or b"").decode()))

        self.slave.instantiate(loggingOn=logging, logMessage=log_message)
        self._start_values = component.start_values

    def set(self, name, value):
        v = self.variables[name]
        if v.type == "Boolean":
            self.slave.setBoolean([v.valueReference], [bool(value)])
        elif v.type == "Int32":
            self.slave.setInt32([v.valueReference], [int(value)])
        else:
            self.slave.setFloat64([v.valueReference], [float(value)])

    def get(self, name):
        v = self.variables[name]
        if v.type == "Boolean":
            return self.slave.getBoolean([v.valueReference])[0]
        if v.type == "Int32":
            return self.slave.getInt32([v.valueReference])[0]
        return self.slave.getFloat64([v.valueReference])[0]

    def apply_start_values(self):
        for name, value in self._start_values.items():
            self.set(name, value)

    def close(self):
        self.slave.terminate()
        self.slave.freeInstance()
        shutil.rmtree(self.unzip_dir, ignore_errors=True)


def simulate(components, connections, stop_time, step_size, record, logging=False):
    """As fmpy_master.simulate; also checks every fmi3DoStep's out-arguments."""
    live = {c.name: _Live3(c, logging) for c in components}
    try:
        for lc in live.values():
            lc.apply_start_values()
            lc.slave.enterInitializationMode(startTime=0.0, stopTime=stop_time)
        for lc in live.values():
            lc.apply_start_values()
        for _ in live:
            _route(live, connections)
        for lc in live.values():
            lc.slave.exitInitializationMode()
        n_steps = int(round(stop_time / step_size))
        rows = [_sample(live, record, 0.0)]
        for k in range(n_steps):
            t = k * step_size
            _route(live, connections)
            for lc in live.values():
                event, terminate, early, last = lc.slave.doStep(
                    currentCommunicationPoint=t, communicationStepSize=step_size
                )
                if event or terminate or early or last != t + step_size:
                    raise AssertionError(
                        f"{lc.name}: fmi3DoStep at t = {t} gave eventHandlingNeeded={event}, "
                        f"terminateSimulation={terminate}, earlyReturn={early}, "
                        f"lastSuccessfulTime={last}"
                    )
            rows.append(_sample(live, record, (k + 1) * step_size))
        dtype = [("time", float)] + [(f"{c}.{v}", float) for c, v in record]
        return np.array(rows, dtype=dtype)
    finally:
        for lc in live.values():
            lc.close()


def _route(live, connections):
    values = [(c, live[c.src].get(c.src_var)) for c in connections]
    for c, value in values:
        live[c.dst].set(c.dst_var, value)


def _sample(live, record, t):
    return tuple([t] + [float(live[c].get(v)) for c, v in record])
