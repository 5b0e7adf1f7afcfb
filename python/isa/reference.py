"""Plain-Python transcriptions of the models in SPEC section 2, written apart from the Rust code.

Each `*_trace` function maps an OP sequence (one sample per communication step) to the MV and
the stuck flag after each sample; element 0 is the rest position after initialisation,
MV = clamp(OP[0]), stuck. `revised`, `two_layer`, ... give the MV alone.
"""


def sgn(v):
    return 1 if v > 0 else (-1 if v < 0 else 0)


def clamp(v):
    return min(max(v, 0.0), 100.0)


class RevisedValve:
    """The revised model one sample at a time (for closed loops); `revised` runs it over a list."""

    def __init__(self, op0, fs, fd):
        self.fs, self.fd = fs, fd
        self.u_prev = clamp(op0)
        self.x, self.cum_u, self.d_prev, self.slipping = self.u_prev, 0.0, 0, False

    @property
    def stuck(self):
        return not self.slipping

    def sample(self, op):
        u = clamp(op)
        du = u - self.u_prev
        d = sgn(du)
        self.cum_u += du
        if self.slipping and d * self.d_prev > 0:
            self.x = u - d * self.fd
            self.cum_u = d * self.fd
        elif abs(self.cum_u) > self.fs:
            s = sgn(self.cum_u)
            self.x = u - s * self.fd
            self.cum_u = s * self.fd
            self.slipping = True
        else:
            self.slipping = False
        self.x = clamp(self.x)
        self.u_prev, self.d_prev = u, d
        return self.x


def revised_trace(ops, fs, fd):
    valve = RevisedValve(ops[0], fs, fd)
    mv, stuck = [valve.x], [valve.stuck]
    for op in ops[1:]:
        mv.append(valve.sample(op))
        stuck.append(valve.stuck)
    return mv, stuck


def two_layer_trace(ops, fs, fd):
    u_prev = clamp(ops[0])
    x, cum_u, slipping = u_prev, 0.0, False
    out, stuck = [x], [True]
    for op in ops[1:]:
        u = clamp(op)
        cum_u += u - u_prev
        if slipping:
            if abs(cum_u) > abs(fd):
                s = sgn(cum_u)
                x = u - s * abs(fd)
                cum_u = s * abs(fd)
            else:
                slipping = False
        elif abs(cum_u) > fs:
            s = sgn(cum_u)
            x = u - s * fd
            cum_u = s * fd
            slipping = True
        x = clamp(x)
        u_prev = u
        out.append(x)
        stuck.append(not slipping)
    return out, stuck


def he_trace(ops, fs, fd):
    u_prev = ops[0]
    x, u_r = clamp(ops[0]), 0.0
    out, stuck = [x], [True]
    for u in ops[1:]:
        cum = u_r + (u - u_prev)
        if abs(cum) > fs:
            x = u - sgn(cum) * fd
            u_r = sgn(cum) * fd
        else:
            u_r = cum
        u_prev = u
        out.append(x)
        stuck.append(abs(cum) <= fs)
    return out, stuck


def kano_trace(ops, fs, fd):
    s_band, j_band = fs + fd, fs - fd
    u_prev = clamp(ops[0])
    x, us, d, du_old, stp = u_prev, u_prev, 0, 0.0, True
    out, stuck = [x], [True]
    for op in ops[1:]:
        u = clamp(op)
        du = u - u_prev
        if du * du_old <= 0 and not stp:
            us, stp = u_prev, True
        if not stp:
            x = u - d * fd
        elif d == 0 and abs(u - us) > fs:
            d = sgn(u - us)
            x, stp = u - d * fd, False
        elif d != 0 and -d * (u - us) > s_band:
            d = -d
            x, stp = u - d * fd, False
        elif d != 0 and d * (u - us) > j_band:
            x, stp = u - d * fd, False
        x = clamp(x)
        du_old, u_prev = du, u
        out.append(x)
        stuck.append(stp)
    return out, stuck


def choudhury_trace(ops, fs, fd):
    j_band = fs - fd
    u_prev = clamp(ops[0])
    x, x_ss, v_old, stuck = u_prev, u_prev, 0, False
    # The published flag starts false; at rest before the first sample the FMU reports stuck.
    out, reported = [x], [True]
    for op in ops[1:]:
        u = clamp(op)
        v = sgn(u - u_prev)
        if v == v_old:
            if stuck:
                if sgn(u - x_ss) * sgn(x_ss - x) == 1:
                    slip = abs(u - x_ss) > j_band
                else:
                    slip = abs(u - x) > fs
                if slip and v != 0:
                    x, stuck = u - v * fd, False
            else:
                x = u - v * fd
        else:
            if not stuck:
                x_ss = u_prev
            if v == 0:
                stuck = True
            elif abs(u - x) > fs:
                x, stuck = u - v * fd, False
            else:
                stuck = True
        x = clamp(x)
        v_old, u_prev = v, u
        out.append(x)
        reported.append(stuck)
    return out, reported


def _mv_only(trace):
    def mv(ops, fs, fd):
        return trace(ops, fs, fd)[0]
    mv.__name__ = trace.__name__.removesuffix("_trace")
    mv.__doc__ = f"The MV of {trace.__name__}."
    return mv


# The one table of models on the Python side: the FMU's `model` code, the model's name, and its
# transcription above (MV and stuck). Everything else (suite.MODELS, the report, the tests) is
# derived from it.
TABLE = (
    (1, "revised", revised_trace),
    (2, "twoLayer", two_layer_trace),
    (3, "he", he_trace),
    (4, "kano", kano_trace),
    (5, "choudhury", choudhury_trace),
)
TRACES = {code: trace for code, _, trace in TABLE}
MODELS = {code: _mv_only(trace) for code, _, trace in TABLE}
NAMES = {code: name for code, name, _ in TABLE}
# The MV alone by name, as the tests call them (the same functions as MODELS').
revised, two_layer, he, kano, choudhury = (MODELS[code] for code, _, _ in TABLE)

