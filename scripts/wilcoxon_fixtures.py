"""Reference p-values of the Wilcoxon signed-rank test for gentlegrip's stats tests.

Run: python3 scripts/wilcoxon_fixtures.py > sim/tests/fixtures/wilcoxon.json
Needs scipy (a reference only; never a runtime dependency).
"""
import json

import numpy as np
from scipy.stats import wilcoxon

rng = np.random.default_rng(7)
cases = []
# Exact regime: no ties, no zeros, small n.
for n in (6, 10, 15, 28):
    x = rng.normal(1.0, 1.0, n)
    y = x + rng.normal(0.4, 1.0, n)
    r = wilcoxon(x, y, method="exact")
    cases.append({"x": x.tolist(), "y": y.tolist(), "method": "exact",
                  "statistic": float(r.statistic), "p": float(r.pvalue)})
# Ties and zeros (success rates in steps of 1/15): normal approximation, zeros dropped.
for n in (12, 28):
    x = (rng.integers(0, 16, n) / 15.0)
    y = np.clip(x + rng.integers(-2, 6, n) / 15.0, 0.0, 1.0)
    r = wilcoxon(x, y, zero_method="wilcox", correction=False, method="approx")
    cases.append({"x": x.tolist(), "y": y.tolist(), "method": "approx",
                  "statistic": float(r.statistic), "p": float(r.pvalue)})
print(json.dumps({"source": "scipy.stats.wilcoxon " + __import__("scipy").__version__, "cases": cases}, indent=1))
