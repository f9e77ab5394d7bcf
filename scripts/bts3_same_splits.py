"""Cross-check `gentlegrip eval bts3` with scikit-learn on the very same splits.

Reads the BTS3 file and the report.json that `gentlegrip eval bts3 --out DIR`
wrote (its `held_out` lists the objects of every objects-out seed), fits
scikit-learn's models on each objects-out split, and prints mean ± sd accuracy.
Then it shows how much one objects-out split varies: scikit-learn's random
forest over five GroupShuffleSplit seeds (the reference 89.2 % is one split).
Nothing here is a fixture; the data stay in ../shared.

    pip install scikit-learn==1.9.1 numpy
    cargo run --release -- eval bts3 --data ../shared/data/bts3/biotac-palmdown-grasps.csv
    python3 scripts/bts3_same_splits.py ../shared/data/bts3/biotac-palmdown-grasps.csv results/bts3/report.json
"""

import csv
import json
import sys

import numpy as np
from sklearn.ensemble import HistGradientBoostingClassifier, RandomForestClassifier
from sklearn.linear_model import LogisticRegression
from sklearn.model_selection import GroupShuffleSplit
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC


class MeanOfForestAndLogistic:
    """The mean of both models' P(slipped), as `gentlegrip eval bts3` computes it."""

    def fit(self, x, y):
        self.models = [
            RandomForestClassifier(300, random_state=0).fit(x, y),
            make_pipeline(StandardScaler(), LogisticRegression(max_iter=5000)).fit(x, y),
        ]
        return self

    def predict(self, x):
        p = np.mean([m.predict_proba(x)[:, 1] for m in self.models], axis=0)
        return (p > 0.5).astype(int)


MODELS = {
    "random forest": lambda: RandomForestClassifier(300, random_state=0),
    "logistic regression": lambda: make_pipeline(StandardScaler(), LogisticRegression(max_iter=5000)),
    "forest + logistic, mean P": MeanOfForestAndLogistic,
    "HistGradientBoosting": HistGradientBoostingClassifier,
    "RBF SVM": lambda: make_pipeline(StandardScaler(), SVC()),
}


def main(data, report):
    rows = list(csv.reader(open(data)))[1:]
    objects = np.array([r[0] for r in rows])
    y = np.array([int(r[1] in ("1", "True", "true")) for r in rows])
    x = np.array([[float(v) for v in r[2:]] for r in rows])
    held_out = json.load(open(report))["held_out"]
    print(f"{len(rows)} grasps, {len(set(objects))} objects; {len(held_out)} objects-out splits from {report}")
    for name, make in MODELS.items():
        acc = []
        for held in held_out:
            test = np.isin(objects, held)
            model = make().fit(x[~test], y[~test])
            acc.append(np.mean(model.predict(x[test]) == y[test]))
        print(f"  {name:<28} {100 * np.mean(acc):5.1f} ± {100 * np.std(acc):.1f} %")
    print("random forest on one GroupShuffleSplit (20 % of the objects) per seed:")
    for seed in [0, 1, 7, 42, 123]:
        train, test = next(GroupShuffleSplit(n_splits=1, test_size=0.2, random_state=seed).split(x, y, objects))
        model = RandomForestClassifier(100, random_state=0).fit(x[train], y[train])
        print(f"  seed {seed:>3}: {100 * np.mean(model.predict(x[test]) == y[test]):5.1f} %")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
