"""Reference LQR gains for libs/lqr.

Solves the continuous algebraic Riccati equation with SciPy for paper 002's
eq 3.4 (A, B as printed in the thesis, §3.2) with Q = I and R = 1 (the
thesis's stated weight) and R = 0.01 (the authors' script, main.mlx in
github.com/macs-lab/ivslip-gripper-control), and prints K = R⁻¹BᵀP and the
closed-loop poles. The values are pasted into libs/lqr/tests/paper002_lqr.rs
(SCIPY_K_R1, SCIPY_K_R001).

    pip install scipy numpy
    python3 scripts/lqr_reference.py
"""

import numpy as np
import scipy.linalg as sl

A = np.array(
    [
        [-0.4540, -1.8970, -0.2360, 7.4770, 0.8250, 2.7930, 0.4520],
        [0, 0, 1, 0, 0, 0, 0],
        [10.1830, 17.5240, 0.5490, -53.3340, 0.3910, -23.7950, 0.5610],
        [0, 0, 0, 0, 1, 0, 0],
        [0.9440, 2.4510, 0, -11.1550, 0.7350, -2.4240, 0],
        [0, 0, 0, 0, 0, 0, 1],
        [9.3760, 17.1690, 0.1340, -49.2050, -0.0560, -19.8440, 0.9250],
    ]
)
B = np.array([[0], [0], [-0.257], [0], [0], [0], [-0.456]])
np.set_printoptions(precision=10)
for r in (1.0, 0.01):
    P = sl.solve_continuous_are(A, B, np.eye(7), np.array([[r]]))
    K = B.T @ P / r
    print(f"R = {r}: K =", repr(K.ravel()))
    print("closed-loop poles =", np.linalg.eigvals(A - B @ K))
