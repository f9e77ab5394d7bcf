"""Reference fits for libs/boosting.

Fits scikit-learn's GradientBoostingClassifier (log-loss, no subsampling,
every feature at every split) on small synthetic two-class data sets with a
few settings, and writes the rows, labels, settings, the per-tree splitter
seeds scikit-learn drew, the test rows and their probabilities to libs/boosting/tests/fixtures/boosting_sklearn.json.

    pip install scikit-learn==1.9.1 numpy
    python3 scripts/boosting_fixtures.py
"""

import json
import pathlib

import numpy as np
import sklearn
from sklearn.ensemble import GradientBoostingClassifier

OUT = pathlib.Path(__file__).resolve().parent.parent / "libs/boosting/tests/fixtures/boosting_sklearn.json"


def data(seed, n, p):
    rng = np.random.RandomState(seed)
    x = rng.randn(n, p) * (1.0 + np.arange(p))
    score = np.sin(x[:, 0]) + 0.3 * x[:, 1] * x[:, 2 % p] - 0.2 * x[:, -1] + 0.5 * rng.randn(n)
    return x, (score > 0.1).astype(int)


def case(seed, n, p, stages, depth, min_split, min_leaf, rate):
    x, y = data(seed, n, p)
    test, _ = data(seed + 100, 80, p)
    m = GradientBoostingClassifier(
        n_estimators=stages,
        max_depth=depth,
        min_samples_split=min_split,
        min_samples_leaf=min_leaf,
        learning_rate=rate,
        random_state=0,
    ).fit(x, y)
    # The per-tree splitter seeds scikit-learn draws: one randint(0, 2**31 - 1)
    # per stage from the model's RandomState (each tree's Splitter.init).
    rs = np.random.RandomState(0)
    seeds = [int(rs.randint(0, 2**31 - 1)) for _ in range(stages)]
    return {
        "splitter_seeds": seeds,
        "stages": stages,
        "max_depth": depth,
        "min_samples_split": min_split,
        "min_samples_leaf": min_leaf,
        "learning_rate": rate,
        "rows": x.tolist(),
        "labels": y.tolist(),
        "test_rows": test.tolist(),
        "test_probabilities": m.predict_proba(test)[:, 1].tolist(),
        "train_probabilities": m.predict_proba(x)[:, 1].tolist(),
    }


def main():
    cases = [
        case(1, 300, 4, 20, 3, 2, 1, 0.1),
        case(2, 500, 6, 15, 9, 60, 1, 0.1),
        case(3, 400, 3, 10, 5, 20, 7, 0.3),
    ]
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps({"sklearn": sklearn.__version__, "cases": cases}))
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
