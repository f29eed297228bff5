#!/usr/bin/env python3
"""mpmath cross-check for lgnc's polynomial roots (tests/roots.rs runs it).

Reads a JSON file (argv[1]): a list of cases, each
  {"coeffs": [c0, c1, ..., cn], "roots": [[re, im], ...], "bounds": [b, ...]}
with the float64 coefficients (ascending) and lgnc's roots and bounds.
For every root, Newton's iteration on the *given* coefficients in 80-digit
arithmetic (mpmath) is started from lgnc's value and run to convergence; the
root it converges to is an exact root of that polynomial to ~70 digits.
Prints, for each case, {"distance": [...], "converged": [...],
"distinct": bool}: the distance from lgnc's root to the converged root, and
whether the converged roots are pairwise distinct (one exact root per printed
root, so the counts agree). Exit status 77 when mpmath is missing.
"""
import json
import sys

try:
    import mpmath as mp
except ImportError as e:  # the Rust test reports this as SKIPPED
    print(f"missing: {e}", file=sys.stderr)
    sys.exit(77)

mp.mp.dps = 80


def newton(c, z):
    """Newton on p = sum c_k z^k from z; returns (root, converged)."""
    dc = [k * c[k] for k in range(1, len(c))]
    for _ in range(200):
        p = mp.polyval(c[::-1], z)
        dp = mp.polyval(dc[::-1], z)
        if dp == 0:
            return z, p == 0
        step = p / dp
        z = z - step
        if abs(step) <= mp.mpf(10) ** -70 * max(abs(z), mp.mpf(10) ** -300):
            return z, True
    return z, False


def main():
    cases = json.load(open(sys.argv[1]))
    out = []
    for case in cases:
        c = [mp.mpf(x) for x in case["coeffs"]]
        dist, conv, found = [], [], []
        for (re, im) in case["roots"]:
            z0 = mp.mpc(re, im)
            z, ok = newton(c, z0)
            dist.append(float(abs(z - z0)))
            conv.append(ok)
            found.append(z)
        tol = mp.mpf(10) ** -40
        distinct = all(
            abs(found[i] - found[j]) > tol * max(abs(found[i]), 1)
            for i in range(len(found))
            for j in range(i + 1, len(found))
        )
        out.append({"distance": dist, "converged": conv, "distinct": distinct})
    print(json.dumps(out))


main()
