"""Plain-Python transcriptions of the models in SPEC section 2, written apart from the Rust code.

Each function maps an OP sequence (one sample per communication step) to the MV after each
sample; element 0 is the rest position after initialisation, MV = clamp(OP[0]).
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


def revised(ops, fs, fd):
    valve = RevisedValve(ops[0], fs, fd)
    return [valve.x] + [valve.sample(op) for op in ops[1:]]


def two_layer(ops, fs, fd):
    u_prev = clamp(ops[0])
    x, cum_u, slipping = u_prev, 0.0, False
    out = [x]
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
    return out


def he(ops, fs, fd):
    u_prev = ops[0]
    x, u_r = clamp(ops[0]), 0.0
    out = [x]
    for u in ops[1:]:
        cum = u_r + (u - u_prev)
        if abs(cum) > fs:
            x = u - sgn(cum) * fd
            u_r = sgn(cum) * fd
        else:
            u_r = cum
        u_prev = u
        out.append(x)
    return out


def kano(ops, fs, fd):
    s_band, j_band = fs + fd, fs - fd
    u_prev = clamp(ops[0])
    x, us, d, du_old, stp = u_prev, u_prev, 0, 0.0, True
    out = [x]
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
    return out


def choudhury(ops, fs, fd):
    j_band = fs - fd
    u_prev = clamp(ops[0])
    x, x_ss, v_old, stuck = u_prev, u_prev, 0, False
    out = [x]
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
    return out


# The one table of models on the Python side: the FMU's `model` code, the model's name, and its
# transcription above. Everything else (suite.MODELS, the report, the tests) is derived from it.
TABLE = (
    (1, "revised", revised),
    (2, "twoLayer", two_layer),
    (3, "he", he),
    (4, "kano", kano),
    (5, "choudhury", choudhury),
)
MODELS = {code: model for code, _, model in TABLE}
NAMES = {code: name for code, name, _ in TABLE}


def physical(ops, fs, fd):
    """What a real sticky valve does (SPEC section 3), in terms of the force on the stem.

    The stem sits still until the command is more than fs away from it, then jumps and moves
    fd behind the command for as long as the command keeps moving the same way.
    """
    u_prev = clamp(ops[0])
    x, moving = u_prev, 0
    out = [x]
    for op in ops[1:]:
        u = clamp(op)
        pushed = u - x
        if moving and sgn(u - u_prev) == moving:
            x = u - moving * fd
        elif abs(pushed) > fs:
            moving = sgn(pushed)
            x = u - moving * fd
        else:
            moving = 0
        x = clamp(x)
        u_prev = u
        out.append(x)
    return out
