"""SPEC section 4 from Python: the packaged FMU in fmpy refuses bad input with fmi2Error and a
log message, and loses nothing. Statuses are read from the raw functions (fmpy's wrappers
would raise), messages from a logger callback of our own."""

import ctypes
import math

import pytest
from fmpy import extract, read_model_description
from fmpy.logging import addLoggerProxy
from fmpy.fmi2 import (
    FMU2Model,
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2FMUstate,
)

OK, ERROR = 0, 3
VR_OP, VR_MV, VR_STUCK, VR_FS, VR_FD, VR_MODEL = 1, 2, 3, 4, 5, 6
libc = ctypes.CDLL(None)
libc.calloc.restype = ctypes.c_void_p
libc.calloc.argtypes = [ctypes.c_size_t, ctypes.c_size_t]
libc.free.argtypes = [ctypes.c_void_p]


class Valve:
    """One fmpy FMU2Slave (or FMU2Model) with a logger that keeps every message."""

    def __init__(self, fmu, guid=None, model_exchange=False):
        md = read_model_description(str(fmu))
        self.messages = []
        self.instances = set()

        def logger(env, instance, status, category, message):
            self.instances.add(instance.decode())
            self.messages.append((status, category.decode(), message.decode()))

        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(libc.calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(libc.free)
        # The FMU passes its text as the argument of "%s"; fmpy's native proxy formats it.
        addLoggerProxy(ctypes.byref(self.callbacks))
        kind = FMU2Model if model_exchange else FMU2Slave
        self.slave = kind(guid=guid or md.guid, unzipDirectory=extract(str(fmu)),
                          modelIdentifier="StictionValve", instanceName="valve")

    def raw(self, name, *args):
        return self.slave._functions[name](self.slave.component, *args)

    def set_real(self, vrs, values):
        n = len(vrs)
        return self.raw("fmi2SetReal", (ctypes.c_uint * n)(*vrs), n, (ctypes.c_double * n)(*values))

    def set_integer(self, vrs, values):
        n = len(vrs)
        return self.raw("fmi2SetInteger", (ctypes.c_uint * n)(*vrs), n, (ctypes.c_int * n)(*values))

    def get_real(self, vrs):
        n = len(vrs)
        out = (ctypes.c_double * n)()
        assert self.raw("fmi2GetReal", (ctypes.c_uint * n)(*vrs), n, out) == OK
        return list(out)

    def step(self, t, h):
        return self.raw("fmi2DoStep", ctypes.c_double(t), ctypes.c_double(h), 1)

    def last_error(self):
        errors = [m for s, _, m in self.messages if s >= ERROR]
        return errors[-1] if errors else ""

    def start(self, fs=32.22, fd=26.72, op=50.0):
        self.slave.instantiate(callbacks=self.callbacks)
        self.slave.setupExperiment(startTime=0.0)
        self.slave.enterInitializationMode()
        assert self.set_real([VR_FS, VR_FD, VR_OP], [fs, fd, op]) == OK
        self.slave.exitInitializationMode()
        return self

    def free(self):
        self.slave.freeInstance()


@pytest.fixture
def valve(fmu):
    v = Valve(fmu).start(fs=1.0, fd=0.5)
    yield v
    v.free()


def test_wrong_guid_is_refused_with_the_reason(fmu):
    v = Valve(fmu, guid="{00000000-0000-0000-0000-000000000000}")
    with pytest.raises(Exception, match="Failed to instantiate"):
        v.slave.instantiate(callbacks=v.callbacks)
    assert any("GUID" in m for _, _, m in v.messages), v.messages
    v.slave.freeLibrary()


@pytest.mark.parametrize("fs,fd,why", [
    (-1.0, 0.0, "fs"), (1.0, 2.0, "fd"), (math.nan, 0.0, "fs"), (1.0, math.inf, "fd"),
])
def test_illegal_parameters_are_refused_naming_the_variable(fmu, fs, fd, why):
    v = Valve(fmu)
    v.slave.instantiate(callbacks=v.callbacks)
    v.slave.setupExperiment(startTime=0.0)
    v.slave.enterInitializationMode()
    # Each value alone may be legal (fd = 2 with the default fs = 32.22); the pair is checked
    # at the latest when initialisation ends.
    status = v.set_real([VR_FS, VR_FD], [fs, fd])
    if status == OK:
        status = v.raw("fmi2ExitInitializationMode")
    assert status == ERROR
    assert why in v.last_error(), v.messages
    v.free()


def test_unknown_model_is_refused(fmu):
    v = Valve(fmu)
    v.slave.instantiate(callbacks=v.callbacks)
    v.slave.setupExperiment(startTime=0.0)
    v.slave.enterInitializationMode()
    assert v.set_integer([VR_MODEL], [6]) == ERROR
    assert "model" in v.last_error()
    v.free()


def test_nan_and_inf_op_fail_the_step_and_keep_the_state(valve):
    assert valve.set_real([VR_OP], [52.0]) == OK
    assert valve.step(0.0, 0.01) == OK
    before = valve.get_real([VR_MV])
    assert before == [51.5]  # broke away: 52 - fd
    state = fmi2FMUstate()
    assert valve.raw("fmi2GetFMUstate", ctypes.byref(state)) == OK
    for bad in (math.nan, math.inf, -math.inf):
        status = valve.set_real([VR_OP], [bad])
        if status == OK:
            status = valve.step(0.01, 0.01)
        assert status == ERROR
        assert "OP" in valve.last_error()
        assert valve.get_real([VR_MV]) == before, "outputs stay readable and unchanged"
        assert valve.raw("fmi2SetFMUstate", state) == OK  # recovers from the Error state
    assert valve.set_real([VR_OP], [53.0]) == OK
    assert valve.step(0.01, 0.01) == OK
    assert valve.get_real([VR_MV]) == [52.5], "the valve went on slipping from where it was"


def test_unknown_value_reference_is_an_error(valve):
    assert valve.set_real([99], [1.0]) == ERROR
    assert "99" in valve.last_error()


def test_fixed_parameter_after_initialisation_is_an_error(valve):
    assert valve.set_real([VR_FS], [2.0]) == ERROR
    assert "fs" in valve.last_error()


def test_step_size_and_time_are_checked(valve):
    for t, h in ((0.0, 0.0), (0.0, -0.01), (5.0, 0.01), (0.0, math.nan)):
        assert valve.step(t, h) == ERROR
        assert valve.last_error()
        assert valve.raw("fmi2Reset") == OK
        valve.slave.setupExperiment(startTime=0.0)
        valve.slave.enterInitializationMode()
        valve.slave.exitInitializationMode()


def test_wrong_call_order_names_function_and_state(fmu):
    v = Valve(fmu)
    v.slave.instantiate(callbacks=v.callbacks)
    assert v.step(0.0, 0.01) == ERROR
    assert "fmi2DoStep" in v.last_error() and "Instantiated" in v.last_error(), v.messages
    v.free()


def test_null_pointers_are_errors(valve):
    assert valve.raw("fmi2SetReal", None, 1, None) == ERROR
    assert valve.raw("fmi2GetReal", None, 1, None) == ERROR
    assert valve.slave._functions["fmi2DoStep"](None, ctypes.c_double(0.0),
                                                ctypes.c_double(0.01), 1) == ERROR


def test_percent_in_a_message_is_not_a_format_directive(fmu):
    v = Valve(fmu)
    v.slave.instanceName = "100%s%n%d"
    v.slave.instantiate(callbacks=v.callbacks)
    v.slave.setupExperiment(startTime=0.0)
    v.slave.enterInitializationMode()
    assert v.set_real([42], [1.0]) == ERROR
    assert "42" in v.last_error(), v.messages
    assert v.instances == {"100%s%n%d"}, "the name reached the logger as text, not as a format"
    v.free()


def test_corrupt_state_bytes_are_refused_and_change_nothing(valve):
    assert valve.set_real([VR_OP], [52.0]) == OK
    assert valve.step(0.0, 0.01) == OK
    good = valve.slave.serializeFMUstate(valve.slave.getFMUstate())
    before = valve.get_real([VR_MV])
    for bad in (b"", good[:-1], good[:10], b"x" * len(good),
                good[:20] + bytes([good[20] ^ 1]) + good[21:]):
        state = fmi2FMUstate()
        buffer = ctypes.create_string_buffer(bad, size=len(bad))
        assert valve.raw("fmi2DeSerializeFMUstate", buffer, len(bad), ctypes.byref(state)) == ERROR
        assert valve.get_real([VR_MV]) == before
    state = valve.slave.deSerializeFMUstate(good)
    valve.slave.setFMUstate(state)
    assert valve.get_real([VR_MV]) == before
