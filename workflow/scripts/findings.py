"""The paper's qualitative findings (its section 8, items 1-5) checked on the case files.

    python workflow/scripts/findings.py --cases results/cases/*.nc --out-md results/findings.md

1. circular co-rotating is the worst case (largest D at the table's revolution);
2. counter-rotation improves the circular chamber (the paper: it splits the
   trapped region; the snapshot figures show it);
3. twin co-rotating is the best case at revolution 15, over 60 % better;
4. twin counter-rotating mixes faster early, twin co-rotating catches up after
   about eight revolutions and passes it;
5. D against revolutions looks alike for the three Re, while higher Re gets
   there sooner in time.
Each is reported per Re with the numbers behind it and a verdict.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from table import load_case, package_version  # noqa: E402

REVS = np.linspace(1.0, 15.0, 57)   # every quarter revolution from 1 to 15
# item 5: the curves of the three Re count as alike if, at every revolution,
# their spread is below this fraction of their mean
LIKENESS = 0.2


def curves(paths):
    """{(geometry, rotation, re): (D on REVS, t_rev)} from complete case files, and the
    last revolution every file reaches."""
    out, last = {}, np.inf
    for p in paths:
        c = load_case(p)
        key = (c["geometry"], c["rotation"], round(float(c["re"]), 6))
        if key in out:
            raise SystemExit(f"findings.py: two files for {key}; give one sweep's cases")
        out[key] = (np.interp(REVS, c["revolution"], c["mixing_index"]),
                    float(c["t_revolution"]))
        last = min(last, float(np.nanmax(c["revolution"])))
    return out, last


def at(D, rev):
    return float(np.interp(rev, REVS, D))


def check(cur, revolution=15.0):
    res = sorted({k[2] for k in cur})
    lines, verdicts = [], {}
    need = [("circular", "co"), ("circular", "counter"), ("twin", "co"), ("twin", "counter")]
    res = [r for r in res if all((g, o, r) in cur for g, o in need)]
    if not res:
        raise SystemExit("findings.py: no Re with all four cases")

    def D(g, o, r, rev=revolution):
        return at(cur[(g, o, r)][0], rev)

    def eps(g, o, r):
        return 100.0 * (1.0 - D(g, o, r) / D("circular", "co", r))

    ok1 = [max(need, key=lambda c: D(*c, r)) == ("circular", "co") for r in res]
    verdicts[1] = all(ok1)
    lines.append("1. **Circular co-rotating is the worst case** (largest D at revolution "
                 f"{revolution:g}): " + "; ".join(
                     f"Re {r:g}: D = {D('circular', 'co', r):.4f} against "
                     f"{min(D(*c, r) for c in need[1:]):.4f}-{max(D(*c, r) for c in need[1:]):.4f}"
                     for r in res) + f". {'Yes' if verdicts[1] else 'No'}.")
    verdicts[2] = all(eps("circular", "counter", r) > 0 for r in res)
    lines.append("2. **Counter-rotation improves the circular chamber**: eps = " + ", ".join(
        f"{eps('circular', 'counter', r):.1f} % (Re {r:g})" for r in res)
        + f". {'Yes' if verdicts[2] else 'No'}; the splitting of the trapped region is seen "
          "in the snapshot figures (`results/figures/snapshots_circular-*`).")
    best = [min(need, key=lambda c: D(*c, r)) for r in res]
    verdicts[3] = all(b == ("twin", "co") and eps("twin", "co", r) > 60.0
                      for b, r in zip(best, res))
    lines.append("3. **Twin co-rotating is the best at revolution 15, over 60 %**: " + "; ".join(
        f"Re {r:g}: best {b[0]} {b[1]}, twin co eps = {eps('twin', 'co', r):.1f} %, "
        f"twin counter {eps('twin', 'counter', r):.1f} %" for b, r in zip(best, res))
        + f". {'Yes' if verdicts[3] else 'Not everywhere'}.")
    cross = []
    for r in res:
        diff = cur[("twin", "co", r)][0] - cur[("twin", "counter", r)][0]   # < 0: co ahead
        early = float(np.mean(diff[REVS <= 4.0])) > 0.0                     # counter ahead early
        after = np.flatnonzero(diff >= 0.0)
        last = REVS[after[-1]] if after.size else None
        passes = after.size == 0 or after[-1] < REVS.size - 1
        cross.append((r, early, None if last is None or not passes else
                      float(REVS[min(after[-1] + 1, REVS.size - 1)]), passes))
    verdicts[4] = all(e and p and c is not None and 4.0 <= c <= 12.0 for _, e, c, p in cross)
    lines.append("4. **Twin counter-rotating faster early, twin co-rotating ahead after about "
                 "eight revolutions**: " + "; ".join(
                     f"Re {r:g}: counter ahead over revolutions 1-4: {'yes' if e else 'no'}, "
                     + (f"co ahead from revolution {c:.2f} on" if c is not None and p
                        else "co not ahead at revolution 15")
                     for r, e, c, p in cross) + f". {'Yes' if verdicts[4] else 'Not everywhere'}.")
    spread = []
    for g, o in need:
        Ds = np.array([cur[(g, o, r)][0] for r in res])
        spread.append((g, o, float(np.max(np.ptp(Ds, axis=0) / np.mean(Ds, axis=0)))))
    t15 = [(r, revolution * cur[("twin", "co", r)][1]) for r in res]
    if len(res) > 1:
        verdicts[5] = all(sp <= LIKENESS for _, _, sp in spread)
        verdict = "Yes" if verdicts[5] else "No"
    else:
        verdict = "Not checked: one Re"
    lines.append("5. **Alike in revolutions, sooner in time at higher Re**: largest spread of D "
                 "across Re at equal revolution (in % of the mean; alike below "
                 f"{100 * LIKENESS:.0f} %): " + ", ".join(
                     f"{g} {o} {100 * sp:.0f} %" for g, o, sp in spread)
                 + f". {verdict}. Sooner in time by construction (omega grows with Re): "
                 + "twin co reaches revolution 15 at " + ", ".join(
                     f"{t:.2f} s (Re {r:g})" for r, t in t15) + ".")
    return lines, verdicts


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", nargs="+", required=True)
    ap.add_argument("--revolution", type=float, default=15.0)
    ap.add_argument("--out-md", required=True)
    a = ap.parse_args(argv)
    cur, last = curves(a.cases)
    title = ["# The paper's qualitative findings (section 8), checked", ""]
    if last < max(a.revolution, REVS[-1]) - 1e-9:
        text = title + [f"Not checked: the runs end at revolution {last:g}; the findings are "
                        f"read up to revolution {REVS[-1]:g}. sphsolver {package_version()}."]
    else:
        lines, verdicts = check(cur, a.revolution)
        text = title + lines + ["", f"Reproduced: {sum(verdicts.values())} of {len(verdicts)} "
                                    f"checked. sphsolver {package_version()}."]
    Path(a.out_md).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out_md).write_text("\n".join(text) + "\n")
    print("\n".join(text))


if __name__ == "__main__":
    main()
