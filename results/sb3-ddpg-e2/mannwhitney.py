"""Mann–Whitney U of two samples of first steps at the criterion ('never' ranks last) and its
exact two-sided permutation p-value over every split of the pooled values.
Usage: python3 mannwhitney.py "A1,A2,…" "B1,B2,…"   (U counts pairs with A later than B)"""
import itertools, sys

def values(arg):
    return [float("inf") if v == "never" else float(v) for v in arg.split(",")]

def u(x, y):
    return sum((a > b) + 0.5 * (a == b) for a in x for b in y)

a, b = values(sys.argv[1]), values(sys.argv[2])
pool, n, mid = a + b, len(a), len(a) * len(b) / 2
observed = abs(u(a, b) - mid)
splits = list(itertools.combinations(range(len(pool)), n))
extreme = sum(abs(u([pool[i] for i in s], [pool[i] for i in range(len(pool)) if i not in s]) - mid)
              >= observed for s in splits)
print(f"U = {u(a, b):g} of {len(a) * len(b)}, two-sided p = {extreme / len(splits):.3f} ({len(splits)} splits)")
