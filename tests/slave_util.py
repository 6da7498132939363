"""Opening FMUs as fmpy slaves with one logger that records every message: `Slave` for
FMI 2.0 (FMU2Slave), `Slave3` for FMI 3.0 (FMU3Slave) with the same methods, and
`open_slave`, which picks by the FMU's fmiVersion, so one test drives both standards.

fmpy's native FMI 2.0 logging proxy keeps a single, process-wide target: the Python
function handed to the last `addLoggerProxy` call. So the tests register one function,
once, that lives as long as the process, and read the messages it recorded. FMI 3.0's
logMessage has no such proxy: each Slave3 hands over its own callback, which records into
the same list under its instance name.
"""

import shutil
import threading
from ctypes import byref

from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave, fmi3Boolean, fmi3FMUState, fmi3String
from fmpy.fmi2 import fmi2FMUstate, fmi2String, fmi2True, fmi2False
from fmpy.logging import addLoggerProxy

class Message(tuple):
    """One logged message, (instance name, status, category, text), and `standard` (2 or 3):
    the callback it came through says which, where an instance name may be used by both (the
    blank-name tests open "   " in FMI 2.0 and in FMI 3.0)."""

    def __new__(cls, name, status, category, text, standard):
        m = super().__new__(cls, (name, status, category, text))
        m.standard = standard
        return m


MESSAGES = []


def _record(env, instance_name, status, category, message):
    MESSAGES.append(
        Message(
            (instance_name or b"").decode(),
            status,
            (category or b"").decode(),
            (message or b"").decode(),
            2,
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


# fmpy changes the process's working directory while it loads a library and then goes back to
# the one it found. Two threads loading at once can leave the process in the other's
# binaries folder, which that thread deletes on close: every later os.getcwd() then fails
# (seen once in CI, in the four-threads test). One load at a time.
_LOAD_LOCK = threading.Lock()


class Slave:
    """An instantiated FMI 2.0 FMU with name-based access to its variables."""

    version = 2

    slave_class = FMU2Slave

    def __init__(self, fmu_path, instance_name, guid=None, logging_on=True):
        self.md = read_model_description(str(fmu_path))
        self.unzip_dir = extract(str(fmu_path))
        self.name = instance_name
        self.vars = {v.name: v for v in self.md.modelVariables}
        with _LOAD_LOCK:
            self.fmu = self.slave_class(
                guid=guid or self.md.guid,
                unzipDirectory=self.unzip_dir,
                modelIdentifier=self.md.coSimulation.modelIdentifier,
                instanceName=instance_name,
            )
        self._instantiate(lambda: self.instantiate(logging_on))

    def instantiate(self, logging_on):
        self.fmu.instantiate(callbacks=CALLBACKS, loggingOn=logging_on)

    def _instantiate(self, instantiate):
        """Runs `instantiate`; if it fails, unloads the library and its directory first."""
        try:
            instantiate()
        except Exception:
            self.fmu.freeLibrary()
            shutil.rmtree(self.unzip_dir, ignore_errors=True)
            raise

    def vr(self, name):
        return self.vars[name].valueReference

    def set_real(self, **values):
        self.fmu.setReal([self.vr(k) for k in values], list(values.values()))

    def get_real(self, *names):
        return self.get_real_vrs([self.vr(n) for n in names])

    def get_real_vrs(self, vrs):
        return self.fmu.getReal(vrs)

    def initialize(self, start_time=0.0, stop_time=None, **start_values):
        if start_values:
            self.set_real(**start_values)
        self.enter_init(start_time, stop_time)
        self.fmu.exitInitializationMode()

    def enter_init(self, start_time=0.0, stop_time=None):
        """SetupExperiment + EnterInitializationMode (one call in FMI 3.0)."""
        self.fmu.setupExperiment(startTime=start_time, stopTime=stop_time)
        self.fmu.enterInitializationMode()

    def messages(self):
        return messages_of(self.name)

    @staticmethod
    def func(name):
        """The C function name of an FMI 2.0 call: DoStep -> fmi2DoStep; GetReal stays."""
        return f"fmi2{name}"

    def do_step(self, t, h):
        self.fmu.doStep(t, h)

    def get_state(self):
        return self.fmu.getFMUState()

    def set_state(self, state):
        self.fmu.setFMUState(state)

    def free_state(self, state):
        self.fmu.freeFMUState(state)

    def serialize(self, state):
        return self.fmu.serializeFMUState(state)

    def deserialize(self, data):
        return self.fmu.deserializeFMUState(data)

    @staticmethod
    def same_handle(state):
        """A copy of the handle's value (to use after the original was freed)."""
        return fmi2FMUstate(state.value)

    def get_real_null(self):
        """fmi2GetReal with NULL arrays and nvr = 1; raises FMICallException unless OK."""
        status = self.fmu.fmi2GetReal(self.fmu.component, None, 1, None)
        if status != 0:
            raise FMICallException("fmi2GetReal", status)

    def free_null(self):
        self.fmu.fmi2FreeInstance(None)

    def set_debug_logging(self, on, categories):
        """fmi2SetDebugLogging's status (fmpy's wrapper raises above Warning)."""
        names = (fmi2String * len(categories))(*[c.encode() for c in categories])
        return self.fmu.fmi2SetDebugLogging(self.fmu.component, fmi2True if on else fmi2False,
                                            len(categories), names)

    def free_instance(self):
        self.fmu.fmi2FreeInstance(self.fmu.component)

    def close(self):
        try:
            self.free_instance()
        finally:
            self.fmu.freeLibrary()
            shutil.rmtree(self.unzip_dir, ignore_errors=True)


def _recorder(instance_name):
    """An FMI 3.0 logMessage callback recording under `instance_name`."""
    def record(env, status, category, message):
        MESSAGES.append(Message(instance_name, status, (category or b"").decode(),
                                (message or b"").decode(), 3))
    return record


class Slave3(Slave):
    """An instantiated FMI 3.0 FMU with the methods of `Slave` (Real = Float64)."""

    version = 3

    slave_class = FMU3Slave

    def instantiate(self, logging_on):
        self.fmu.instantiate(loggingOn=logging_on, logMessage=_recorder(self.name))

    @staticmethod
    def func(name):
        """DoStep -> fmi3DoStep, GetReal -> fmi3GetFloat64 (FMI 3.0's names)."""
        return "fmi3" + {"GetReal": "GetFloat64", "SetReal": "SetFloat64"}.get(name, name)

    def set_real(self, **values):
        self.fmu.setFloat64([self.vr(k) for k in values], list(values.values()))

    def get_real_vrs(self, vrs):
        return self.fmu.getFloat64(vrs)

    def enter_init(self, start_time=0.0, stop_time=None):
        self.fmu.enterInitializationMode(startTime=start_time, stopTime=stop_time)

    @staticmethod
    def same_handle(state):
        return fmi3FMUState(state.value)

    def get_real_null(self):
        status = self.fmu.fmi3GetFloat64(self.fmu.component, None, 1, None, 1)
        if status != 0:
            raise FMICallException("fmi3GetFloat64", status)

    def free_null(self):
        self.fmu.fmi3FreeInstance(None)

    def set_debug_logging(self, on, categories):
        names = (fmi3String * len(categories))(*[c.encode() for c in categories])
        return self.fmu.fmi3SetDebugLogging(self.fmu.component, fmi3Boolean(on),
                                            len(categories), names)

    def free_instance(self):
        self.fmu.fmi3FreeInstance(self.fmu.component)


def open_slave(fmu_path, instance_name, **kwargs):
    """A `Slave` or `Slave3`, as the FMU's modelDescription.xml says."""
    version = read_model_description(str(fmu_path)).fmiVersion
    cls = Slave3 if version.startswith("3") else Slave
    return cls(fmu_path, instance_name, **kwargs)


def run_steps(slave, inputs, step_size, outputs, t_start=0.0):
    """Steps `slave` once per entry of `inputs` (dicts of input values set before the step);
    returns the listed outputs after each step."""
    rows = []
    t = t_start
    for values in inputs:
        if values:
            slave.set_real(**values)
        slave.do_step(t, step_size)
        t += step_size
        rows.append(tuple(slave.get_real(*outputs)))
    return rows
