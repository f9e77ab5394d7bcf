"""Reference fits for libs/sindy.

Simulates a small controlled quadratic system (RK4), differentiates it with
pysindy's FiniteDifference (order 2), and fits pysindy's SINDy with a degree-2
PolynomialLibrary over the state and the input, with and without the cross
products, and its STLSQ (threshold 0.1, alpha 0.05, unbias). Writes the time, states, input, derivatives, the
library's feature names and the coefficients to
libs/sindy/tests/fixtures/sindy_pysindy.json.

    pip install pysindy==2.1.0 numpy
    python3 scripts/sindy_fixtures.py
"""

import json
import pathlib

import numpy as np
import pysindy as ps

OUT = pathlib.Path(__file__).resolve().parent.parent / "libs/sindy/tests/fixtures/sindy_pysindy.json"


def rhs(x, u):
    a, b, c = x
    return np.array(
        [
            -0.5 * a + 2.0 * b + 0.3 * u,
            -1.5 * a - 0.2 * b + 0.8 * a * c,
            -c + 0.6 * a * a - 0.4 * u,
        ]
    )


def main():
    dt, n = 0.01, 600
    t = np.arange(n) * dt
    u = np.sin(1.7 * t) + 0.5 * np.cos(0.6 * t)
    x = np.zeros((n, 3))
    x[0] = [1.0, -0.5, 0.3]
    for k in range(n - 1):
        # RK4 with the input held over the step.
        k1 = rhs(x[k], u[k])
        k2 = rhs(x[k] + 0.5 * dt * k1, u[k])
        k3 = rhs(x[k] + 0.5 * dt * k2, u[k])
        k4 = rhs(x[k] + dt * k3, u[k])
        x[k + 1] = x[k] + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    x_dot = ps.FiniteDifference(order=2)._differentiate(x, t)
    model = ps.SINDy(
        optimizer=ps.STLSQ(threshold=0.1, alpha=0.05),
        feature_library=ps.PolynomialLibrary(degree=2),
    )
    model.fit(x, t=t, x_dot=x_dot, u=u.reshape(-1, 1), feature_names=["a", "b", "c", "u"])
    # Without the cross products, as paper 002's authors fitted (their
    # model_fit_sindy.ipynb: PolynomialLibrary(include_interaction=False)).
    squares = ps.SINDy(
        optimizer=ps.STLSQ(threshold=0.1, alpha=0.05),
        feature_library=ps.PolynomialLibrary(degree=2, include_interaction=False),
    )
    squares.fit(x, t=t, x_dot=x_dot, u=u.reshape(-1, 1), feature_names=["a", "b", "c", "u"])
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(
        json.dumps(
            {
                "pysindy": ps.__version__ if hasattr(ps, "__version__") else "2.1.0",
                "t": t.tolist(),
                "x": x.tolist(),
                "u": u.tolist(),
                "x_dot": np.asarray(x_dot).tolist(),
                "features": model.get_feature_names(),
                "coefficients": model.coefficients().tolist(),
                "features_without_interactions": squares.get_feature_names(),
                "coefficients_without_interactions": squares.coefficients().tolist(),
            }
        )
    )
    model.print()
    squares.print()
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
