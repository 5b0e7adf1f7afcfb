"""The revised stiction model as a pythonfmu FMU: the comparison point for the fmpy benchmark.
Same interface and timing as StictionValve (one sample per doStep, OP sampled at t)."""

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real


def _clamp(v):
    return min(max(v, 0.0), 100.0)


class PyStictionValve(Fmi2Slave):
    author = "StictionValve benchmark"
    description = "Revised binary-tree stiction model (Li 2015) in Python"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.OP = 0.0
        self.MV = 0.0
        self.fs = 32.22
        self.fd = 26.72
        self.model = 1
        self._started = False
        self.register_variable(Real("OP", causality=Fmi2Causality.input))
        self.register_variable(Real("MV", causality=Fmi2Causality.output))
        self.register_variable(Real("fs", causality=Fmi2Causality.parameter,
                                    variability=Fmi2Variability.fixed))
        self.register_variable(Real("fd", causality=Fmi2Causality.parameter,
                                    variability=Fmi2Variability.fixed))
        self.register_variable(Integer("model", causality=Fmi2Causality.parameter,
                                       variability=Fmi2Variability.fixed))

    def exit_initialization_mode(self):
        self._u_prev = _clamp(self.OP)
        self.MV = self._u_prev
        self._cum, self._d_prev, self._slipping = 0.0, 0, False

    def do_step(self, current_time, step_size):
        u = _clamp(self.OP)
        du = u - self._u_prev
        d = (du > 0) - (du < 0)
        self._cum += du
        if self._slipping and d * self._d_prev > 0:
            self.MV = u - d * self.fd
            self._cum = d * self.fd
        elif abs(self._cum) > self.fs:
            s = (self._cum > 0) - (self._cum < 0)
            self.MV = u - s * self.fd
            self._cum = s * self.fd
            self._slipping = True
        else:
            self._slipping = False
        self.MV = _clamp(self.MV)
        self._u_prev, self._d_prev = u, d
        return True
