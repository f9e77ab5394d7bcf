"""Reference fits for libs/logistic.

Fits scikit-learn's LogisticRegression (L2, lbfgs driven to a tight tolerance) on
features standardised with StandardScaler, for a few small synthetic data sets
and values of C, and writes the rows, labels, weights (on the standardised
features), intercepts and probabilities to
libs/logistic/tests/fixtures/logistic_sklearn.json.

    pip install scikit-learn==1.9.1 numpy
    python3 scripts/logistic_fixtures.py
"""

import json
import pathlib

import numpy as np
import sklearn
from sklearn.linear_model import LogisticRegression
from sklearn.preprocessing import StandardScaler

OUT = pathlib.Path(__file__).resolve().parent.parent / "libs/logistic/tests/fixtures/logistic_sklearn.json"


def case(seed, n, p, c, offset):
    rng = np.random.RandomState(seed)
    centred = rng.randn(n, p) * (1.0 + np.arange(p))
    x = centred + offset * np.arange(p)
    w = rng.randn(p)
    y = (centred @ w / (1.0 + np.arange(p)).sum() + 0.7 * rng.randn(n) > 0.2).astype(int)
    z = StandardScaler().fit_transform(x)
    m = LogisticRegression(C=c, tol=1e-12, max_iter=100000).fit(z, y)
    return {
        "c": c,
        "rows": x.tolist(),
        "labels": y.astype(bool).tolist(),
        "weights": m.coef_[0].tolist(),
        "intercept": float(m.intercept_[0]),
        "probabilities": m.predict_proba(z)[:, 1].tolist(),
    }


def main():
    cases = [
        case(1, 80, 4, 1.0, 0.0),
        case(2, 120, 10, 0.1, 100.0),
        case(3, 60, 3, 10.0, 2000.0),
    ]
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps({"sklearn": sklearn.__version__, "cases": cases}, indent=1))
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
