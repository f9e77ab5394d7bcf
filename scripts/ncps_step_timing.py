"""Time one ncps CfC step on PyTorch with one thread, for comparison with
`cargo bench --bench firm_grasp` (firm_grasp/cfc-step-23x64).

CfC(23, 64) with ncps's default backbone (128 units, one layer, LeCun tanh),
batch 1, 32 steps with time spans, repeated; prints the time per step.

    pip install ncps==1.0.1 torch
    python3 scripts/ncps_step_timing.py
"""

import time

import torch
from ncps.torch import CfC


def main():
    torch.set_num_threads(1)
    torch.manual_seed(0)
    rnn = CfC(23, 64, batch_first=True).eval()
    x = torch.randn(1, 32, 23)
    ts = torch.full((1, 32, 1), 0.004)
    with torch.no_grad():
        for _ in range(20):
            rnn(x, timespans=ts)
        runs = 200
        start = time.perf_counter()
        for _ in range(runs):
            rnn(x, timespans=ts)
        elapsed = time.perf_counter() - start
    per_sequence = elapsed / runs
    print(f"ncps CfC(23, 64), 32 steps: {per_sequence * 1e3:.3f} ms, {per_sequence / 32 * 1e6:.1f} µs a step")


if __name__ == "__main__":
    main()
