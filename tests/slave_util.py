"""Opening FMUs as fmpy FMU2Slave instances with one logger that records every message.

fmpy's native logging proxy keeps a single, process-wide target: the Python function handed
to the last `addLoggerProxy` call. So the tests register one function, once, that lives as
long as the process, and read the messages it recorded.
"""

import shutil
from ctypes import byref

from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy

MESSAGES = []


def _record(env, instance_name, status, category, message):
    MESSAGES.append(
        (
            (instance_name or b"").decode(),
            status,
            (category or b"").decode(),
            (message or b"").decode(),
        )
    )


CALLBACKS = fmi2CallbackFunctions()
CALLBACKS.logger = fmi2CallbackLoggerTYPE(_record)
CALLBACKS.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
CALLBACKS.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
addLoggerProxy(byref(CALLBACKS))


def messages_of(instance_name):
    """Every message an instance logged so far, as (status, category, text)."""
    return [(s, c, m) for name, s, c, m in MESSAGES if name == instance_name]


class Slave:
    """An instantiated FMU with name-based access to its variables."""

    def __init__(self, fmu_path, instance_name, guid=None, logging_on=True):
        self.md = read_model_description(str(fmu_path))
        self.unzip_dir = extract(str(fmu_path))
        self.name = instance_name
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.fmu = FMU2Slave(
            guid=guid or self.md.guid,
            unzipDirectory=self.unzip_dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        self.fmu.instantiate(callbacks=CALLBACKS, loggingOn=logging_on)

    def vr(self, name):
        return self.vars[name].valueReference

    def set_real(self, **values):
        self.fmu.setReal([self.vr(k) for k in values], list(values.values()))

    def get_real(self, *names):
        return self.fmu.getReal([self.vr(n) for n in names])

    def initialize(self, start_time=0.0, stop_time=None, **start_values):
        self.fmu.setupExperiment(startTime=start_time, stopTime=stop_time)
        if start_values:
            self.set_real(**start_values)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def messages(self):
        return messages_of(self.name)

    def close(self):
        try:
            self.fmu.fmi2FreeInstance(self.fmu.component)
        finally:
            self.fmu.freeLibrary()
            shutil.rmtree(self.unzip_dir, ignore_errors=True)


def run_steps(slave, inputs, step_size, outputs, t_start=0.0):
    """Steps `slave` once per entry of `inputs` (dicts of input values set before the step);
    returns the listed outputs after each step."""
    rows = []
    t = t_start
    for values in inputs:
        if values:
            slave.set_real(**values)
        slave.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step_size)
        t += step_size
        rows.append(tuple(slave.get_real(*outputs)))
    return rows
