"""Dual numbers for the compiled kernel (kernel.py).

A scalar is the tuple (value, d/dtheta1, d/dtheta2, d/dtheta6, d/dtheta7); a vector is a tuple of
three scalars. Every operation applies the chain rule, so whatever the kernel builds from them
carries exact first derivatives with respect to q = (theta1, theta2, theta6, theta7).

numba compiles these functions; without numba (or with NUMBA_DISABLE_JIT=1) the same code runs as
plain Python, slower but with the same numbers.
"""
from __future__ import annotations

import hashlib
import math
import os
from pathlib import Path

try:  # numba is the fast path; without it the same code runs in Python
    from numba import config as numba_config, njit as _njit, prange

    def njit(*args, **kwargs):
        """numba.njit with numpy's error model: a division by zero gives inf or NaN, which the
        kernels turn into reason bits, instead of a check and a Python exception at every division
        (the kernel is 11 % faster, the criterion 30 %; the numbers are otherwise the same)."""
        kwargs.setdefault('error_model', 'numpy')
        return _njit(*args, **kwargs)
except ImportError:  # pragma: no cover - exercised only where numba is missing
    def njit(*args, **kwargs):
        if args and callable(args[0]):
            return args[0]
        return lambda f: f

    prange = range
    numba_config = None

#: cache compiled code on disk (HAND_GRASP_NUMBA_CACHE=0 turns it off)
CACHE = os.environ.get('HAND_GRASP_NUMBA_CACHE', '1') != '0'

#: the modules whose compiled functions call one another (numba inlines across them)
COMPILED_SOURCES = ('model/dualmath.py', 'model/kernel.py', 'sim/engine.py', 'sim/workpiece.py', 'monitor/step.py')


def sources_digest() -> str:
    """A short hash of :data:`COMPILED_SOURCES` (their bytes)."""
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for rel in COMPILED_SOURCES:
        try:
            h.update((root / rel).read_bytes())
        except OSError:
            h.update(b'absent ' + rel.encode())
    return h.hexdigest()[:16]


def _versioned_cache_dir() -> None:
    """Numba keys a cached function on its own file only, so a kernel of engine.py that inlines
    kernel.finger would load stale machine code from its cache after kernel.py changed (two
    processes then give different last digits). With NUMBA_CACHE_DIR set, the cache goes to a
    subdirectory named by :func:`sources_digest`: a change to any compiled module compiles afresh."""
    base = os.environ.get('NUMBA_CACHE_DIR')
    if CACHE and base and numba_config is not None:
        numba_config.CACHE_DIR = os.path.join(base, f'hand_grasp-{sources_digest()}')


def _one_cache_per_file() -> None:
    """numba names a cache directory after the path a module was imported by. The nodes import
    hand_grasp through colcon's build/hand_grasp/hand_grasp (a symlink to the sources), a process
    started in the repository imports the sources themselves: each compiled everything again, about
    70 s on a fresh machine. Keyed by the real path, both use one cache (the same file, the same
    stamp). numba has no public hook for this: a locator of its own kind goes first in its list."""
    try:
        from numba.core.caching import CacheImpl, UserProvidedCacheLocator
    except ImportError:  # pragma: no cover - another numba layout: two caches, slower only
        return

    class RealPathCacheLocator(UserProvidedCacheLocator):
        @classmethod
        def from_function(cls, py_func, py_file):
            return super().from_function(py_func, os.path.realpath(py_file))

    if not any(c.__name__ == 'RealPathCacheLocator' for c in CacheImpl._locator_classes):
        CacheImpl._locator_classes.insert(0, RealPathCacheLocator)


_versioned_cache_dir()
if CACHE and numba_config is not None:
    _one_cache_per_file()

#: LLVM flags of the dual-number operations only: they let x * 0.0 and x + 0.0 fold, so the
#: derivatives that are zero by construction (theta1's before the flexion, ...) cost nothing. No
#: reassociation or contraction: no rounding changes (docs/model.md §2, Implementation).
DUAL_FLAGS = {'nnan', 'ninf', 'nsz'}
dual_op = njit(cache=CACHE, fastmath=DUAL_FLAGS)


# --- scalars ------------------------------------------------------------------------------------
@dual_op
def const(x):
    """A constant (zero derivatives)."""
    return (x, 0.0, 0.0, 0.0, 0.0)


@dual_op
def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3], a[4] + b[4])


@dual_op
def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3], a[4] - b[4])


@dual_op
def neg(a):
    return (-a[0], -a[1], -a[2], -a[3], -a[4])


@dual_op
def addf(a, s):
    """a + s, s a float."""
    return (a[0] + s, a[1], a[2], a[3], a[4])


@dual_op
def mul(a, b):
    return (a[0] * b[0], a[1] * b[0] + a[0] * b[1], a[2] * b[0] + a[0] * b[2], a[3] * b[0] + a[0] * b[3],
            a[4] * b[0] + a[0] * b[4])


@dual_op
def mulf(a, s):
    """a * s, s a float."""
    return (a[0] * s, a[1] * s, a[2] * s, a[3] * s, a[4] * s)


@dual_op
def div(a, b):
    q = a[0] / b[0]
    inv = 1.0 / b[0]
    return (q, (a[1] - q * b[1]) * inv, (a[2] - q * b[2]) * inv, (a[3] - q * b[3]) * inv, (a[4] - q * b[4]) * inv)


@dual_op
def chain(a, v, g):
    """f(a) given f(a0) = v and f'(a0) = g."""
    return (v, a[1] * g, a[2] * g, a[3] * g, a[4] * g)


@dual_op
def sqrt_(a):
    s = math.sqrt(max(a[0], 0.0))
    return chain(a, s, 0.5 / s if s > 0.0 else 0.0)


@dual_op
def sin_(a):
    return chain(a, math.sin(a[0]), math.cos(a[0]))


@dual_op
def cos_(a):
    return chain(a, math.cos(a[0]), -math.sin(a[0]))


@dual_op
def acos_(a):
    """acos; the caller records a reason when |a| > 1 (the value is taken at the clip)."""
    c = min(1.0, max(-1.0, a[0]))
    return chain(a, math.acos(c), -1.0 / math.sqrt(max(1.0 - c * c, 1e-300)))


@dual_op
def atan2_(y, x):
    r2 = x[0] * x[0] + y[0] * y[0]
    if r2 == 0.0:
        r2 = 1.0
    a, b = x[0] / r2, y[0] / r2
    return (math.atan2(y[0], x[0]), y[1] * a - x[1] * b, y[2] * a - x[2] * b, y[3] * a - x[3] * b,
            y[4] * a - x[4] * b)


# --- angles carried by their cosine and sine ------------------------------------------------------
@dual_op
def cs_acos(c):
    """(cos, sin) of acos(c): c and sqrt(1 - c^2), c clipped to [-1, 1] (as :func:`acos_`; the caller
    records a reason when |c| > 1)."""
    cc = (min(1.0, max(-1.0, c[0])), c[1], c[2], c[3], c[4])
    return cc, sqrt_(sub(const(1.0), mul(cc, cc)))


@dual_op
def cs_add(a, b):
    """(cos, sin) of the angle a + b, from those of a and b."""
    return sub(mul(a[0], b[0]), mul(a[1], b[1])), add(mul(a[1], b[0]), mul(a[0], b[1]))


@dual_op
def cs_sub(a, b):
    """(cos, sin) of the angle a - b, from those of a and b."""
    return add(mul(a[0], b[0]), mul(a[1], b[1])), sub(mul(a[1], b[0]), mul(a[0], b[1]))


# --- vectors --------------------------------------------------------------------------------------
@dual_op
def vconst(x, y, z):
    return (const(x), const(y), const(z))


@dual_op
def vadd(a, b):
    return (add(a[0], b[0]), add(a[1], b[1]), add(a[2], b[2]))


@dual_op
def vsub(a, b):
    return (sub(a[0], b[0]), sub(a[1], b[1]), sub(a[2], b[2]))


@dual_op
def vneg(a):
    return (neg(a[0]), neg(a[1]), neg(a[2]))


@dual_op
def vscale(a, s):
    """a * s, s a dual scalar."""
    return (mul(a[0], s), mul(a[1], s), mul(a[2], s))


@dual_op
def vscalef(a, s):
    """a * s, s a float."""
    return (mulf(a[0], s), mulf(a[1], s), mulf(a[2], s))


@dual_op
def vdot(a, b):
    return add(add(mul(a[0], b[0]), mul(a[1], b[1])), mul(a[2], b[2]))


@dual_op
def vcross(a, b):
    return (sub(mul(a[1], b[2]), mul(a[2], b[1])), sub(mul(a[2], b[0]), mul(a[0], b[2])),
            sub(mul(a[0], b[1]), mul(a[1], b[0])))


@dual_op
def vnorm(a):
    return sqrt_(vdot(a, a))


@dual_op
def vunit(a):
    n = vnorm(a)
    return (div(a[0], n), div(a[1], n), div(a[2], n))


@dual_op
def vcomb(a, ca, b, cb):
    """a * ca + b * cb (ca, cb dual scalars)."""
    return vadd(vscale(a, ca), vscale(b, cb))


@dual_op
def signed_angle(a, b, axis):
    """rad, the angle that turns direction a to direction b about the unit axis (both normal to it)."""
    return atan2_(vdot(vcross(a, b), axis), vdot(a, b))


@dual_op
def turn(v, axis, cs):
    """v (normal to the unit axis) turned about it by the angle of (cosine, sine) cs (dual scalars):
    v cos + (axis x v) sin."""
    return vcomb(v, cs[0], vcross(axis, v), cs[1])


@dual_op
def turn_y(v, c, s):
    """v turned about y by the angle of cosine c and sine s (dual scalars): z towards x."""
    return (add(mul(c, v[0]), mul(s, v[2])), v[1], sub(mul(c, v[2]), mul(s, v[0])))
