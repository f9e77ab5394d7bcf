"""Reference fits for the 1-D Gaussian mixture of estimators/gmm-contact.

Fits scikit-learn's GaussianMixture (K = 3, diagonal covariances, reg_covar 1e-6,
tol 1e-3, max_iter 100) to a handful of 8 x 5 tactile images, started from the
same deterministic point as the Rust code (weights 1/K, means at the (k + 1/2)/K
quantiles of the sorted pixels, every variance the pixels' variance + reg_covar),
and writes weights, means, variances, posteriors and iteration counts to
estimators/gmm-contact/tests/fixtures/gmm_sklearn.json.

    pip install scikit-learn==1.9.1 numpy
    python3 scripts/gmm_fixtures.py
"""

import json
import pathlib

import numpy as np
import sklearn
from sklearn.mixture import GaussianMixture

K = 3
REG = 1e-6
OUT = pathlib.Path(__file__).resolve().parent.parent / "estimators/gmm-contact/tests/fixtures/gmm_sklearn.json"


def images():
    rng = np.random.RandomState(4)
    yy, xx = np.mgrid[0:8, 0:5]
    out = []
    for cy, cx, amp, sigma, noise in [
        (3.0, 2.0, 400.0, 1.0, 3.0),    # central press
        (1.0, 0.5, 250.0, 0.8, 3.0),    # near the tip, off centre
        (5.5, 3.5, 600.0, 1.5, 5.0),    # broad, strong
        (3.0, 2.0, 40.0, 1.0, 3.0),     # light touch
        (0.0, 0.0, 0.0, 1.0, 3.0),      # no contact: noise only
    ]:
        blob = amp * np.exp(-((yy - cy) ** 2 + (xx - cx) ** 2) / (2 * sigma ** 2))
        out.append((blob + noise * rng.randn(8, 5)).ravel())
    return out


def start(x):
    s = np.sort(x)
    n = len(x)
    means = np.array([s[min(int((k + 0.5) / K * n), n - 1)] for k in range(K)])
    var = x.var() + REG
    return np.full(K, 1.0 / K), means, np.full(K, var)


def main():
    cases = []
    for x in images():
        w0, m0, v0 = start(x)
        gm = GaussianMixture(
            n_components=K,
            covariance_type="diag",
            reg_covar=REG,
            tol=1e-3,
            max_iter=100,
            weights_init=w0,
            means_init=m0.reshape(-1, 1),
            precisions_init=(1.0 / v0).reshape(-1, 1),
        ).fit(x.reshape(-1, 1))
        cases.append(
            {
                "pixels": x.tolist(),
                "weights": gm.weights_.tolist(),
                "means": gm.means_.ravel().tolist(),
                "variances": gm.covariances_.ravel().tolist(),
                "posteriors": gm.predict_proba(x.reshape(-1, 1)).tolist(),
                "iterations": int(gm.n_iter_),
                "converged": bool(gm.converged_),
                "lower_bound": float(gm.lower_bound_),
            }
        )
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(
        json.dumps({"sklearn": sklearn.__version__, "k": K, "reg_covar": REG, "cases": cases}, indent=1)
    )
    print(f"wrote {OUT} ({len(cases)} cases, scikit-learn {sklearn.__version__})")


if __name__ == "__main__":
    main()
