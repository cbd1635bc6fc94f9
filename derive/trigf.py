"""Single-precision sine and cosine emitted into the float model (generated/ph15_genf.c).

Why: newlib's ``sinf``/``cosf`` always link their large-argument path
(``__ieee754_rem_pio2f`` > ``__kernel_rem_pio2f`` > ``scalbnf``, 480 B of static stack on
the Cortex-M4F), which dominated the static stack of ``ph15_step``. The float model now
carries its own ``ph15_genf_sincos`` (static, so nothing is exported): one argument
reduction and both kernels per angle, float and 32/64-bit integer arithmetic only, a
32-byte table, a few words of stack, every finite float accepted.

Algorithm (the C text is ``C_SOURCE``; the constants are checked in verify/test_trigf.py):

* ``|x| < 2^-12``: sin x = x and cos x = 1 are the correctly rounded results (x^2/6 and
  x^2/2 are below half an ulp), and x = -0 keeps its sign.
* ``|x| < 32``: Cody-Waite reduction (W. J. Cody, W. Waite, *Software Manual for the
  Elementary Functions*, Prentice-Hall 1980, ch. 8) with fdlibm's three-part pi/2 of
  e_rem_pio2f.c (``pio2_1`` 17 bits, ``pio2_2`` 14 bits, ``pio2_2t``): n = round(x 2/pi),
  ``x - n pio2_1`` and ``n pio2_2`` are exact for |n| < 2^7, the tail of the second
  subtraction is recovered as in Dekker's Fast2Sum (T. J. Dekker, "A floating-point
  technique for extending the available precision", Numer. Math. 18, 1971), so r is a
  head + tail pair ``y[0] + y[1]``. The branch-free path is the joint range |q| <= 4.
* ``|x| >= 32`` (finite): Payne-Hanek reduction (M. Payne, R. Hanek, "Radian reduction
  for trigonometric functions", SIGNUM Newsletter 18(1), 1983) in integer arithmetic:
  x = m 2^(e-23) with a 24-bit integer m is multiplied by a 96-bit window of the bits of
  2/pi that starts where m 2^(e-23) b_i 2^-i stops being a multiple of 4 (three 32x32->64
  multiplies), giving x 2/pi mod 4 in 2.62 fixed point; the rounded quadrant is removed,
  the fraction normalised and multiplied by pi/2 in 32.32 fixed point, and split into a
  float head (24 bits, exact) and tail. The table holds a zero word and the first 224
  bits of 2/pi (enough for e <= 127).
* Kernels on |r| <= pi/4: fdlibm's k_sinf.c and k_cosf.c (Sun Microsystems, 1993; the
  float translation by Ian Lance Taylor, Cygnus Support, as in newlib), coefficients and
  evaluation order unchanged, with one fix: the ``qx`` of k_cosf.c is rounded to a
  multiple of 2^-24 so that ``1 - qx`` is exact, which is what the double k_cos.c does
  with its low word.
* NaN and +-Inf give NaN (``x - x``), as sinf/cosf do.

Accuracy, measured by verify/test_trigf.py (every float with |x| < 32, plus random and
special large arguments) against double sin/cos: below ``ULP_BOUND`` (0.87) ulp of the exact
result for every finite float, the 1 ulp <= 2u|result| that the float rounding analysis
of verify/test_generated_c.py assumes for every sin/cos.

``merge_sincos`` rewrites the CasADi float kernels' ``sinf``/``cosf`` calls: the first
call on an angle becomes one ``ph15_genf_sincos`` (a struct of both values), the other
call of the pair reads the stored member.
"""

from __future__ import annotations

import re

import mpmath

#: Stated accuracy of ph15_genf_sincos (max error in ulps of the exact value, all floats).
#: Measured once over every positive finite float (PH15_TRIGF_FULL=1 pytest
#: verify/test_trigf.py; the negative ones are mirror images): sin 0.8601 ulp at
#: x = 0x1.0e3006p+101, cos 0.8549 ulp at x = 0x1.b942bep+67; for |x| < 32 (checked on every
#: run): sin 0.8378 ulp at x = 25.97, cos 0.8481 ulp at x = 2.3747.
ULP_BOUND = 0.87
#: The arguments of those maxima, re-checked on every run.
WORST_ARGUMENTS = (0x72071803, 0x615CA15F, 0x41CFCC79, 0x4017FB98)

#: Words of the table: one zero word (the Payne-Hanek window may start before bit 1 of 2/pi
#: for 32 <= |x| < 2^24), then the first 224 bits of 2/pi.
TABLE_WORDS = 8

FDLIBM_NOTICE = (
    " * The kernels ph15_genf_ksin and ph15_genf_kcos and the constants of the Cody-Waite\n"
    " * reduction are from fdlibm (k_sinf.c, k_cosf.c, e_rem_pio2f.c; float version by\n"
    " * Ian Lance Taylor, Cygnus Support):\n"
    " *   Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.\n"
    " *   Developed at SunPro, a Sun Microsystems, Inc. business.\n"
    " *   Permission to use, copy, modify, and distribute this software is freely granted,\n"
    " *   provided that this notice is preserved.\n"
)


def two_over_pi_words(n_words: int = TABLE_WORDS - 1) -> tuple[int, ...]:
    """The first 32 n_words bits of the binary expansion of 2/pi, as 32-bit words."""
    with mpmath.workdps(40 + 10 * n_words):
        scaled = mpmath.floor((2 / mpmath.pi) * mpmath.mpf(2) ** (32 * n_words))
    value = int(scaled)
    return tuple((value >> (32 * (n_words - 1 - i))) & 0xFFFFFFFF for i in range(n_words))


def _table() -> str:
    words = [0, *two_over_pi_words()]
    cells = [f"0x{w:08x}u" for w in words]
    rows = [", ".join(cells[i : i + 4]) for i in range(0, len(cells), 4)]
    return ",\n  ".join(rows)


C_SOURCE = (
    """
/* Single-precision sine and cosine of the float model (generated by derive/trigf.py,
 * which documents the algorithm and its sources; verify/test_trigf.py measures it):
 * Cody-Waite reduction for |x| < 32, integer Payne-Hanek reduction beyond, fdlibm
 * kernels on |r| <= pi/4; below 0.87 ulp for every finite float, NaN for NaN and +-Inf.
 * No libm call, no double, 32-byte table, a few words of stack.
"""
    + FDLIBM_NOTICE
    + """ */
typedef struct {
  float s;
  float c;
} ph15_genf_sc;

static uint32_t ph15_genf_bits(float x) {
  union { float f; uint32_t u; } v;
  v.f = x;
  return v.u;
}

static float ph15_genf_from_bits(uint32_t u) {
  union { float f; uint32_t u; } v;
  v.u = u;
  return v.f;
}

/* a zero word, then the bits of 2/pi: bit i of 2/pi (weight 2^-i) is table bit i + 31 */
static const uint32_t ph15_genf_2opi[8] = {
  """
    + _table()
    + """
};

/* Payne-Hanek for |x| >= 32 (ix: bits of |x|): x 2/pi = n + f, |f| <= 1/2; returns n mod 4
 * and stores f pi/2 as y[0] + y[1]. */
static uint32_t ph15_genf_reduce_large(uint32_t ix, float y[2]) {
  const uint32_t e = (ix >> 23) - 127u;
  const uint32_t m = (ix & 0x007fffffu) | 0x00800000u;
  /* |x| = m 2^(e-23): the bits of weight 2^-i with i < e - 24 only add multiples of 4 */
  const uint32_t j = e + 7u;
  const uint32_t k = j >> 5;
  const uint32_t sh = j & 31u;
  uint32_t w0 = ph15_genf_2opi[k];
  uint32_t w1 = ph15_genf_2opi[k + 1u];
  uint32_t w2 = ph15_genf_2opi[k + 2u];
  uint64_t p1;
  uint64_t p2;
  uint64_t mid;
  uint64_t a;
  uint64_t d;
  uint64_t mag;
  uint64_t q;
  uint32_t hi;
  uint32_t n;
  uint32_t neg;
  uint32_t nz;
  uint32_t hb;
  float yh;
  float yl;
  float scale;
  if (sh != 0u) {
    w0 = (w0 << sh) | (w1 >> (32u - sh));
    w1 = (w1 << sh) | (w2 >> (32u - sh));
    w2 = (w2 << sh) | (ph15_genf_2opi[k + 3u] >> (32u - sh));
  }
  /* (m * w0:w1:w2) mod 2^96, keeping its top 64 bits: x 2/pi mod 4 in 2.62 fixed point */
  p2 = (uint64_t)m * w2;
  p1 = (uint64_t)m * w1;
  mid = (p2 >> 32) + (p1 & 0xffffffffu);
  hi = m * w0 + (uint32_t)(p1 >> 32) + (uint32_t)(mid >> 32);
  a = ((uint64_t)hi << 32) | (mid & 0xffffffffu);
  /* round to the nearest quadrant; d = f 2^62 in two's complement */
  n = (uint32_t)((a + ((uint64_t)1u << 61)) >> 62);
  d = a - ((uint64_t)n << 62);
  neg = (uint32_t)(d >> 63);
  mag = (neg != 0u) ? (0u - d) : d;
  /* normalise |f| 2^62 to [2^63, 2^64) with nz leading zeros (nz <= 63, also for f = 0) */
  nz = 0u;
  if ((mag >> 32) == 0u) { mag <<= 32; nz += 32u; }
  if ((mag >> 48) == 0u) { mag <<= 16; nz += 16u; }
  if ((mag >> 56) == 0u) { mag <<= 8; nz += 8u; }
  if ((mag >> 60) == 0u) { mag <<= 4; nz += 4u; }
  if ((mag >> 62) == 0u) { mag <<= 2; nz += 2u; }
  if ((mag >> 63) == 0u) { mag <<= 1; nz += 1u; }
  /* times pi/2 = 0xc90fdaa2 2^-31: |r| = q 2^-(61 + nz) */
  q = (mag >> 32) * 0xc90fdaa2u + (((mag & 0xffffffffu) * 0xc90fdaa2u) >> 32);
  hb = (uint32_t)(q >> 40);
  scale = ph15_genf_from_bits((106u - nz) << 23);
  yh = (float)hb * scale;
  yl = (float)(uint32_t)((q >> 8) & 0xffffffffu) * (scale * 0x1p-32f);
  y[0] = yh + yl;
  y[1] = yl - (y[0] - yh);
  if (neg != 0u) {
    y[0] = -y[0];
    y[1] = -y[1];
  }
  return n & 3u;
}

/* fdlibm k_sinf.c: sin(x + y) for |x| <= pi/4, |y| <= ulp(x) */
static float ph15_genf_ksin(float x, float y) {
  const float z = x * x;
  const float v = z * x;
  const float r = 8.3333337680e-03f + z * (-1.9841270114e-04f + z * (2.7557314297e-06f
                  + z * (-2.5050759689e-08f + z * 1.5896910177e-10f)));
  return x - ((z * (0.5f * y - v * r) - y) - v * -1.6666667163e-01f);
}

/* fdlibm k_cosf.c: cos(x + y) for |x| <= pi/4, |y| <= ulp(x); qx a multiple of 2^-24 */
static float ph15_genf_kcos(float x, float y) {
  const uint32_t ix = ph15_genf_bits(x) & 0x7fffffffu;
  const float z = x * x;
  const float r = z * (4.1666667908e-02f + z * (-1.3888889225e-03f + z * (2.4801587642e-05f
                  + z * (-2.7557314297e-07f + z * (2.0875723372e-09f + z * -1.1359647598e-11f)))));
  float out;
  if (ix < 0x3e99999au) {
    out = 1.0f - (0.5f * z - (z * r - x * y));
  } else {
    /* |x|/4 (0.28125 above 0.78125), rounded down to a multiple of 2^-24 */
    const float qx = (ix > 0x3f480000u) ? 0.28125f
                                        : ph15_genf_from_bits((ix - 0x01000000u) & 0xfffffff8u);
    out = (1.0f - qx) - ((0.5f * z - qx) - (z * r - x * y));
  }
  return out;
}

/* sin and cos of x: below 0.87 ulp for every finite float; NaN for NaN and +-Inf */
static ph15_genf_sc ph15_genf_sincos(float x) {
  const uint32_t ix = ph15_genf_bits(x) & 0x7fffffffu;
  ph15_genf_sc out;
  float y[2];
  float s;
  float c;
  uint32_t n;
  if (ix < 0x39800000u) {
    out.s = x;
    out.c = 1.0f;
  } else if (ix >= 0x7f800000u) {
    out.s = x - x;
    out.c = out.s;
  } else {
    if (ix < 0x42000000u) {
      /* Cody-Waite: x - n (pio2_1 + pio2_2 + pio2_2t), first two products exact */
      const float xn = x * 6.3661980629e-01f + ((x < 0.0f) ? -0.5f : 0.5f);
      const int32_t ni = (int32_t)xn; /* |xn| < 21: round(x 2/pi), halves away from 0 */
      const float fn = (float)ni;
      const float r1 = x - fn * 1.5707855225e+00f;
      const float p2 = fn * 1.0804273188e-05f;
      const float h = r1 - p2;
      const float t = ((r1 - h) - p2) - fn * 6.0770999344e-11f;
      y[0] = h + t;
      y[1] = (h - y[0]) + t;
      n = (uint32_t)ni & 3u;
    } else {
      n = ph15_genf_reduce_large(ix, y);
      if (x < 0.0f) {
        y[0] = -y[0];
        y[1] = -y[1];
        n = (4u - n) & 3u;
      }
    }
    s = ph15_genf_ksin(y[0], y[1]);
    c = ph15_genf_kcos(y[0], y[1]);
    switch (n) {
      case 0u: out.s = s; out.c = c; break;
      case 1u: out.s = c; out.c = -s; break;
      case 2u: out.s = -s; out.c = -c; break;
      default: out.s = -c; out.c = s; break;
    }
  }
  return out;
}
"""
)

_CALL = re.compile(r"^  (a\d+)=(sinf|cosf)\((a\d+)\);$")
_ASSIGN = re.compile(r"^  (a\d+)=(.*);$")
_DECL = re.compile(r"^  ph15_genf_real a\d+(, a\d+)*;$")
_KERNEL = re.compile(r"^static int casadi_f\d+\(.*\) \{$")


def _merge_kernel(lines: list[str]) -> list[str]:
    """One kernel body (straight-line CasADi SX code): sinf/cosf pairs -> one sincos."""
    value: dict[str, str] = {}  # variable -> identity of the value it holds
    slot: dict[str, str] = {}  # value identity -> struct variable holding its sin and cos
    fresh = 0
    out: list[str] = []
    for line in lines:
        call = _CALL.match(line)
        if call:
            dst, fn, src = call.groups()
            key = value.get(src)
            if key is None:
                raise ValueError(f"trig argument {src} has no known value: {line!r}")
            member = "s" if fn == "sinf" else "c"
            if key not in slot:
                slot[key] = f"sc{len(slot)}"
                out.append(f"  {slot[key]}=ph15_genf_sincos({src});")
            out.append(f"  {dst}={slot[key]}.{member};")
            fresh += 1
            value[dst] = f"#{fresh}"
            continue
        if "sinf(" in line or "cosf(" in line:
            raise ValueError(f"unexpected trig call form: {line!r}")
        assign = _ASSIGN.match(line)
        if assign:
            dst, rhs = assign.groups()
            fresh += 1
            # an input element is the same value wherever it is loaded (CasADi may reload it)
            value[dst] = rhs if re.fullmatch(r"arg\[\d+\]\[\d+\]", rhs) else f"#{fresh}"
        elif re.search(r"\ba\d+\s*=", line) or re.search(r"\b(for|while|goto)\b", line):
            raise ValueError(f"kernel is not straight-line assignments: {line!r}")
        out.append(line)
    if slot:
        decl = max(i for i, ln in enumerate(out) if _DECL.match(ln))
        out.insert(decl + 1, f"  ph15_genf_sc {', '.join(sorted(slot.values()))};")
    return out


def merge_sincos(text: str) -> str:
    """Replace the float kernels' sinf/cosf by ph15_genf_sincos, one call per angle."""
    lines = text.split("\n")
    out: list[str] = []
    i = 0
    while i < len(lines):
        out.append(lines[i])
        if _KERNEL.match(lines[i]):
            end = lines.index("}", i + 1)
            out.extend(_merge_kernel(lines[i + 1 : end]))
            i = end
            continue
        i += 1
    merged = "\n".join(out)
    if re.search(r"\b(sinf|cosf)\(", merged):
        raise ValueError("sinf/cosf left outside the kernels")
    return merged
