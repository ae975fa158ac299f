"""A power ``d**p`` that compiled loops can vectorise, for contacts of any exponent.

``math.pow`` is a call into the C library, which no loop around it can vectorise (numba's
pip builds have no vector maths library). A chain whose exponents differ from contact to
contact (a disordered chain) then spends most of each force evaluation in it. :func:`power`
computes ``exp(p log d)`` from polynomials and bit operations only, so a loop of it runs in
the processor's vector lanes, and keeps the logarithm in two doubles (a leading part and
its remainder) so that the product ``p log d``, which may be large, loses nothing: the result
is within about one unit in the last place of the exact power (tested against ``np.power``,
tests/test_power.py).

The steps, for a normal ``d > 0``:

1. ``d = 2**k m`` with ``m`` in ``[sqrt(1/2), sqrt(2))``, read from the bits of ``d``;
2. ``log m = 2 atanh(s)``, ``s = (m - 1) / (m + 1)``, ``|s| < 0.172``: the series
   ``2 (s + s**3 / 3 + s**5 / 5 + ...)`` to ``s**21`` (truncation below 1e-19), with the
   rounding error of the quotient ``s`` kept by a fused multiply-add;
3. ``y = p (k log 2 + log m)`` in two parts;
4. ``exp(y) = 2**j exp(r)``, ``j`` the integer nearest ``y / log 2``, ``|r| <= log(2) / 2``:
   the Taylor series of ``exp(r)`` to ``r**13`` (truncation below 1e-17), and ``2**j`` built
   from its bits.

An overlap below the smallest normal double (2.2e-308) gives 0, as does one whose power
underflows (``p log d < -708``); a power beyond the float range is ``inf``, NaN stays NaN.
"""

from __future__ import annotations

import math

import numba
from llvmlite import ir
from numba import types
from numba.extending import intrinsic


@intrinsic
def _bits(typingctx, x):
    """The bits of a float64 as an int64 (a reinterpretation, no conversion)."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))
    return types.int64(types.float64), codegen


@intrinsic
def _from_bits(typingctx, i):
    """The float64 whose bits are the int64 ``i``."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())
    return types.float64(types.int64), codegen


@intrinsic
def _fma(typingctx, a, b, c):
    """``a * b + c`` rounded once (the processor's fused multiply-add)."""
    def codegen(context, builder, signature, args):
        double = ir.DoubleType()
        fn = builder.module.declare_intrinsic("llvm.fma", [double],
                                              ir.FunctionType(double, [double] * 3))
        return builder.call(fn, args)
    return types.float64(types.float64, types.float64, types.float64), codegen


# log 2 in two parts: the leading one has 32 significant bits, so its product with any
# exponent of a double (|k| < 2**11) is exact
_LN2_HI = 0.6931471803691238   # 0x3FE62E42FEE00000
_LN2_LO = 1.9082149292705877e-10
_INV_LN2 = 1.4426950408889634
_SQRT_HALF_BITS = 0x3FE6A09E667F3BCD   # the bits of sqrt(1/2)
# 1.5 * 2**52: adding it to a double below 2**51 in size rounds to an integer held in the low
# bits of the sum, which converts between integers and doubles without a conversion instruction
_ROUNDER = 6755399441055744.0
_ROUNDER_BITS = 0x4338000000000000
_SMALLEST_NORMAL = 2.2250738585072014e-308
_EXP_MIN, _EXP_MAX = -708.0, 709.78
#: Coefficients of ``(atanh(s) / s - 1) / s**2`` in ``z = s**2``, and of ``(exp(r) - 1) / r``
#: in ``r``, lowest order first.
_LOG_SERIES = tuple(1.0 / (2 * k + 3) if k < 10 else 0.0 for k in range(16))
_EXP_SERIES = tuple(1.0 / math.factorial(k + 1) if k < 13 else 0.0 for k in range(16))


@numba.njit(cache=True, _nrt=False, inline="always")
def _estrin(x, c):
    """``sum_k c[k] x**k`` for 16 coefficients ``c`` (zeros pad shorter series), by Estrin's
    scheme: pairs, then pairs of pairs, so the chain of dependent operations is 4 long, not 15.
    """
    x2 = x * x
    x4 = x2 * x2
    x8 = x4 * x4
    p0 = _fma(c[1], x, c[0])
    p1 = _fma(c[3], x, c[2])
    p2 = _fma(c[5], x, c[4])
    p3 = _fma(c[7], x, c[6])
    p4 = _fma(c[9], x, c[8])
    p5 = _fma(c[11], x, c[10])
    p6 = _fma(c[13], x, c[12])
    p7 = _fma(c[15], x, c[14])
    q0 = _fma(p1, x2, p0)
    q1 = _fma(p3, x2, p2)
    q2 = _fma(p5, x2, p4)
    q3 = _fma(p7, x2, p6)
    return _fma(_fma(q3, x4, q2), x8, _fma(q1, x4, q0))


@numba.njit(cache=True, _nrt=False, inline="always")
def nearest_integer(x):
    """The integer nearest ``|x| < 2**51``, as a double, by adding and taking away
    ``_ROUNDER`` (additions vectorise; ``math.floor`` is a library call that keeps a loop from
    it)."""
    return (x + _ROUNDER) - _ROUNDER


@numba.njit(cache=True, _nrt=False, inline="always")
def _log2parts(d):
    """``log d`` as ``(hi, lo)``, ``hi + lo`` to about 2**-100 relative, for a normal ``d > 0``."""
    bits = _bits(d)
    k = (bits - _SQRT_HALF_BITS) >> 52                  # d = 2**k m
    m = _from_bits(bits - (k << 52))                   # in [sqrt(1/2), sqrt(2))
    e = _from_bits(k + _ROUNDER_BITS) - _ROUNDER       # k as a double
    f = m - 1.0                                        # exact
    u = 2.0 + f
    u_lo = (2.0 - u) + f                               # u + u_lo = 2 + f exactly
    inverse = 1.0 / u
    s = f * inverse
    s_lo = (_fma(-s, u, f) - s * u_lo) * inverse       # s + s_lo = f / (2 + f)
    z = s * s
    series = _estrin(z, _LOG_SERIES)
    a, b = e * _LN2_HI, 2.0 * s
    hi = a + b
    bb = hi - a
    lo = (a - (hi - bb)) + (b - bb)                    # hi + lo = a + b exactly
    lo += e * _LN2_LO + 2.0 * s_lo + 2.0 * s * z * series
    return hi, lo


@numba.njit(cache=True, _nrt=False, inline="always")
def _exp2parts(y_hi, y_lo):
    """``exp(y_hi + y_lo)`` for ``_EXP_MIN <= y_hi <= _EXP_MAX``."""
    t = y_hi * _INV_LN2 + _ROUNDER
    j = _bits(t) - _ROUNDER_BITS                       # nearest integer to y / log 2
    jd = t - _ROUNDER
    r = (y_hi - jd * _LN2_HI) - jd * _LN2_LO + y_lo    # |r| <= log(2) / 2 (plus rounding)
    w = r * _estrin(r, _EXP_SERIES)                   # exp(r) - 1
    # 2**j as two factors, so that j = 1024 (y near the top of the range) stays representable
    half = j >> 1
    scale_a = _from_bits((half + 1023) << 52)
    scale_b = _from_bits((j - half + 1023) << 52)
    return ((1.0 + w) * scale_a) * scale_b


@numba.njit(cache=True, _nrt=False, inline="always")
def power(d, p):
    """``d**p`` for an overlap ``d >= 0`` and an exponent ``p > 0``, without a library call.

    Parameters
    ----------
    d : float
        The base; 0 (or below the smallest normal double, 2.2e-308) gives 0.
    p : float
        The exponent, ``p > 0``.

    Returns
    -------
    float
        ``d**p`` within about one unit in the last place; 0 when it underflows, ``inf``
        beyond the float range, NaN for a NaN ``d``.
    """
    x = max(d, _SMALLEST_NORMAL)
    hi, lo = _log2parts(x)
    y_hi = p * hi
    y_lo = _fma(p, hi, -y_hi) + p * lo
    clipped = min(max(y_hi, _EXP_MIN), _EXP_MAX)
    result = _exp2parts(clipped, y_lo)
    result = 0.0 if (y_hi < _EXP_MIN or d < _SMALLEST_NORMAL) else result
    result = math.inf if y_hi > _EXP_MAX else result
    return d if d != d else result
