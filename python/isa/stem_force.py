"""A second derivation of the five models, from the force on the stem (SPEC section 3).

`reference.py` transcribes each paper's own state (cum_u, u_r, us, x_ss, the flags). Here every
model is the same physical picture instead: a stem at x, a command u, the net force u - x, and a
sliding direction (0 at rest). The papers differ only in when the stem starts and keeps sliding:

- revised, kano, choudhury: a resting stem breaks away once |u - x| > fs (kano's S and J
  thresholds measured from the stop point, and choudhury's J from x_ss, are the same fs measured
  from the stem, since a stem stops fd behind the command); it keeps sliding, fd behind, while
  the command keeps moving the same way, and stops when the command stops or reverses;
- twoLayer: a sliding stem keeps sliding while |u - x| > |fd| in whichever way the force points
  (so a sharp reversal drags it backwards);
- he: no sliding state at all; every sample is a break-away problem, with no input clamp.

Valid for 0 <= fd <= fs and OP starting within the travel (where the papers' state is exactly
the force). Each function returns (mv, stuck), element 0 the rest at OP(0), element n the
answer to OP(n); `stuck` is true while the stem does not slide.
"""

from fractions import Fraction


# Exact arithmetic: the papers carry the force in a running sum, which rounds differently from
# u - x; in exact rationals (each float input and parameter taken at its exact value) a tie is
# a tie, and the comparison with the transcriptions shows where rounding decides.
def _in_exact_arithmetic(model):
    def run(ops, fs, fd):
        mv, stuck = model([Fraction(float(u)) for u in ops], Fraction(float(fs)),
                          Fraction(float(fd)))
        return [float(x) for x in mv], stuck
    run.__name__, run.__doc__ = model.__name__, model.__doc__
    return run


def _exceeds(force, threshold):
    return abs(force) > threshold


def _sign(v):
    return 1 if v > 0 else (-1 if v < 0 else 0)


def _travel(v):
    return min(max(v, Fraction(0)), Fraction(100))


def _slides_with_the_command(ops, fs, fd, first_flag_stuck=True):
    """revised / kano / choudhury. `first_flag_stuck=False` is choudhury's published start:
    its stuck flag is false until the command first moves, so a held start reads "not stuck"."""
    u_prev = _travel(ops[0])
    x, sliding = u_prev, 0
    mv, stuck = [x], [True]
    started = first_flag_stuck
    for op in ops[1:]:
        u = _travel(op)
        going = _sign(u - u_prev)
        if going:
            started = True
        if sliding and going == sliding:
            x = u - sliding * fd
        elif _exceeds(u - x, fs):
            sliding = _sign(u - x)
            x = u - sliding * fd
        else:
            sliding = 0
        x = _travel(x)
        u_prev = u
        mv.append(x)
        stuck.append(sliding == 0 and started)
    return mv, stuck


@_in_exact_arithmetic
def revised(ops, fs, fd):
    return _slides_with_the_command(ops, fs, fd)


@_in_exact_arithmetic
def kano(ops, fs, fd):
    return _slides_with_the_command(ops, fs, fd)


@_in_exact_arithmetic
def choudhury(ops, fs, fd):
    return _slides_with_the_command(ops, fs, fd, first_flag_stuck=False)


@_in_exact_arithmetic
def two_layer(ops, fs, fd):
    x = _travel(ops[0])
    sliding = 0
    mv, stuck = [x], [True]
    for op in ops[1:]:
        u = _travel(op)
        force = u - x
        if sliding and _exceeds(force, abs(fd)):
            sliding = _sign(force)
            x = u - sliding * abs(fd)
        elif sliding:
            sliding = 0
        elif _exceeds(force, fs):
            sliding = _sign(force)
            x = u - sliding * fd
        x = _travel(x)
        mv.append(x)
        stuck.append(sliding == 0)
    return mv, stuck


@_in_exact_arithmetic
def he(ops, fs, fd):
    x = _travel(ops[0])
    mv, stuck = [x], [True]
    for u in ops[1:]:
        force = u - x
        slides = _exceeds(force, fs)
        if slides:
            x = u - _sign(force) * fd
        mv.append(x)
        stuck.append(not slides)
    return mv, stuck


MODELS = {1: revised, 2: two_layer, 3: he, 4: kano, 5: choudhury}
