#!/usr/bin/env python3
"""Reference values of tests/experiments/test_gate_stats.cc, computed once by this script and written into
the test, two ways, both independent of gate_stats.cc:

1. Python's standard library:
- exact p-values by brute-force enumeration of the null distribution (every sign pattern for Wilcoxon,
  every assignment of ranks to the first sample for Mann-Whitney) with exact fractions;
- normal approximations from their textbook formulas (SciPy's wilcoxon(..., alternative="greater",
  correction=True) and mannwhitneyu(..., alternative="greater", use_continuity=True,
  method="asymptotic")) with math.erfc;
- Fisher's one-sided p as an exact sum of hypergeometric terms (math.comb);
- the published critical values: Wilcoxon n = 10, one-sided 5 %: T = 10 (P(T <= 10) <= 0.05 <
  P(T <= 11)); Mann-Whitney n1 = n2 = 9, one-sided 5 %: U = 21.

2. SciPy (Debian's python3-scipy, 1.10.1 when the values were written; it is installed for
   /usr/bin/python3), where it is importable: scipy.stats.wilcoxon, mannwhitneyu and fisher_exact with
   alternative="greater". The script checks that both ways agree to 1e-12 and exits 1 otherwise.

Usage: /usr/bin/python3 test_gate_stats_reference.py  (prints the values with 17 significant digits)
"""
import itertools
import math
from fractions import Fraction


def midranks(values):
    order = sorted(range(len(values)), key=lambda i: values[i])
    ranks = [0.0] * len(values)
    ties = 0.0
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            ranks[order[k]] = (i + 1 + j + 1) / 2
        t = j - i + 1
        ties += t ** 3 - t
        i = j + 1
    return ranks, ties


def sf(z):
    return 0.5 * math.erfc(z / math.sqrt(2))


def wilcoxon_exact(d):
    d = [x for x in d if x != 0]
    ranks, _ = midranks([abs(x) for x in d])
    t = sum(r for r, x in zip(ranks, d) if x > 0)
    n = len(d)
    hits = 0
    for signs in itertools.product([0, 1], repeat=n):
        if sum(r for r, s in zip(range(1, n + 1), signs) if s) >= t:
            hits += 1
    return t, Fraction(hits, 2 ** n)


def wilcoxon_approx(d):
    d = [x for x in d if x != 0]
    ranks, ties = midranks([abs(x) for x in d])
    t = sum(r for r, x in zip(ranks, d) if x > 0)
    n = len(d)
    var = n * (n + 1) * (2 * n + 1) / 24 - ties / 48
    return t, sf((t - n * (n + 1) / 4 - 0.5) / math.sqrt(var))


def mwu_exact(x, y):
    ranks, _ = midranks(x + y)
    m, n = len(x), len(y)
    u = sum(ranks[:m]) - m * (m + 1) / 2
    hits = total = 0
    for chosen in itertools.combinations(range(1, m + n + 1), m):
        total += 1
        if sum(chosen) - m * (m + 1) / 2 >= u:
            hits += 1
    return u, Fraction(hits, total)


def mwu_approx(x, y):
    ranks, ties = midranks(x + y)
    m, n = len(x), len(y)
    N = m + n
    u = sum(ranks[:m]) - m * (m + 1) / 2
    var = m * n / 12 * ((N + 1) - ties / (N * (N - 1)))
    return u, sf((u - m * n / 2 - 0.5) / math.sqrt(var))


def fisher_greater(ea, ta, eb, tb):
    N, K = ta + tb, ea + eb
    total = math.comb(N, ta)
    return Fraction(sum(math.comb(K, k) * math.comb(N - K, ta - k) for k in range(ea, min(K, ta) + 1)), total)


WILCOXON_EXACT = [1.83, -0.42, 0.97, 2.61, 0.35, 1.12, -0.08, 0.77, 1.49, 0.21]
WILCOXON_TIES = [0.5, 0.5, -0.5, 1.0, 1.0, 1.5, -1.5, 2.0, 0.0, 2.5, 0.5, 3.0]
MWU_X = [3.1, 2.7, 4.4, 3.9, 5.2, 2.2, 4.8, 3.5, 4.1]
MWU_Y = [2.0, 2.9, 1.6, 3.3, 2.4, 1.9, 3.0, 2.6, 1.2, 3.7]
MWU_TIES_X = [1, 2, 2, 3, 3, 3, 4, 5, 5, 6]
MWU_TIES_Y = [1, 1, 2, 2, 3, 3, 4, 4, 4]

def scipy_check():
    """Recomputes every value with SciPy and compares; prints why it is skipped if SciPy is absent."""
    try:
        import scipy
        from scipy import stats
    except ImportError:
        print("scipy: not importable by this Python; run /usr/bin/python3 (Debian python3-scipy)")
        return
    table_a = [-1, -2, -3, -4, 5, 6, 7, 8, 9, 10]
    table_b = [-1, -2, -3, 4, -5, 6, 7, 8, 9, 10]
    mwu_a = ([7, 8, 9, 10, 11, 12, 13, 17, 18], [1, 2, 3, 4, 5, 6, 14, 15, 16])
    mwu_b = ([7, 8, 9, 10, 11, 12, 13, 16, 18], [1, 2, 3, 4, 5, 6, 14, 15, 17])
    wil = lambda d, m: stats.wilcoxon(d, alternative="greater", method=m, zero_method="wilcox",
                                      correction=True).pvalue
    mwu = lambda x, y, m: stats.mannwhitneyu(x, y, alternative="greater", method=m, use_continuity=True).pvalue
    fish = lambda ea, ta, eb, tb: stats.fisher_exact([[ea, ta - ea], [eb, tb - eb]], alternative="greater")[1]
    pairs = [
        ("wilcoxon exact", wil(WILCOXON_EXACT, "exact"), float(wilcoxon_exact(WILCOXON_EXACT)[1])),
        ("wilcoxon ties", wil(WILCOXON_TIES, "approx"), wilcoxon_approx(WILCOXON_TIES)[1]),
        ("wilcoxon table T=10", wil(table_a, "exact"), 43 / 1024),
        ("wilcoxon table T=11", wil(table_b, "exact"), 27 / 512),
        ("mann-whitney exact", mwu(MWU_X, MWU_Y, "exact"), float(mwu_exact(MWU_X, MWU_Y)[1])),
        ("mann-whitney ties", mwu(MWU_TIES_X, MWU_TIES_Y, "asymptotic"), mwu_approx(MWU_TIES_X, MWU_TIES_Y)[1]),
        ("mann-whitney table U=21", mwu(*mwu_a, "exact"), float(mwu_exact(*mwu_a)[1])),
        ("mann-whitney table U=22", mwu(*mwu_b, "exact"), float(mwu_exact(*mwu_b)[1])),
    ]
    for args in [(7, 20, 2, 22), (3, 240, 0, 240), (40, 240, 4, 240), (0, 10, 5, 10)]:
        pairs.append(("fisher greater %r" % (args,), fish(*args), float(fisher_greater(*args))))
    worst = 0.0
    for name, sp, ours in pairs:
        print("scipy %s %s: p = %.17g (standard library: %.17g)" % (scipy.__version__, name, sp, ours))
        worst = max(worst, abs(sp - ours))
    print("scipy: largest difference %.3g" % worst)
    if worst > 1e-12:
        raise SystemExit("scipy and the standard-library values disagree by more than 1e-12")


if __name__ == "__main__":
    t, p = wilcoxon_exact(WILCOXON_EXACT)
    print("wilcoxon exact: T+ = %r, p = %s = %.17g" % (t, p, float(p)))
    t, p = wilcoxon_approx(WILCOXON_TIES)
    print("wilcoxon ties (approx): T+ = %r, p = %.17g" % (t, p))
    p10 = wilcoxon_exact([-(i + 1) for i in range(10)])  # T+ = 0; the table's lower tail by symmetry
    lower = lambda c: Fraction(sum(1 for s in itertools.product([0, 1], repeat=10)
                                   if sum(r for r, b in zip(range(1, 11), s) if b) <= c), 1024)
    print("wilcoxon n=10: P(T <= 10) = %s = %.17g, P(T <= 11) = %s" % (lower(10), float(lower(10)), lower(11)))
    u, p = mwu_exact(MWU_X, MWU_Y)
    print("mann-whitney exact: U = %r, p = %s = %.17g" % (u, p, float(p)))
    u, p = mwu_approx(MWU_TIES_X, MWU_TIES_Y)
    print("mann-whitney ties (approx): U = %r, p = %.17g" % (u, p))
    low = lambda c: Fraction(sum(1 for ch in itertools.combinations(range(1, 19), 9) if sum(ch) - 45 <= c),
                             math.comb(18, 9))
    print("mann-whitney 9x9: P(U <= 21) = %.17g, P(U <= 22) = %.17g" % (float(low(21)), float(low(22))))
    for args in [(7, 20, 2, 22), (3, 240, 0, 240), (40, 240, 4, 240), (0, 10, 5, 10)]:
        print("fisher greater %r: p = %.17g" % (args, float(fisher_greater(*args))))
    scipy_check()
