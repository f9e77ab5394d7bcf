"""Reference CfC runs for libs/cfc.

Builds two ncps CfC networks with fixed seeds, runs each on a random
sequence (with per-step time spans for the first, none for the second), and
writes the weights (PyTorch state_dict names, each weight [out][in]), the
inputs, the time spans and the outputs to libs/cfc/tests/fixtures/cfc_ncps.json.

- `default`: CfC(23, 16, backbone_units=32, backbone_layers=1), mode
  "default", the LeCun tanh backbone, time spans in [0.02, 0.06] s;
- `no_gate`: CfC(5, 8, backbone_units=16, backbone_layers=2), mode
  "no_gate", no time spans (ncps then uses 1.0).

    pip install ncps==1.0.1 torch
    python3 scripts/cfc_fixtures.py
"""

import json
import pathlib

import torch
from ncps.torch import CfC

OUT = pathlib.Path(__file__).resolve().parent.parent / "libs/cfc/tests/fixtures/cfc_ncps.json"


def case(name, inputs, units, backbone_units, backbone_layers, mode, steps, spans, seed):
    torch.manual_seed(seed)
    rnn = CfC(
        inputs,
        units,
        mode=mode,
        backbone_units=backbone_units,
        backbone_layers=backbone_layers,
        backbone_dropout=0.0,
        batch_first=True,
    ).eval()
    x = torch.randn(1, steps, inputs)
    ts = (0.02 + 0.04 * torch.rand(1, steps, 1)) if spans else None
    with torch.no_grad():
        y, h = rnn(x, timespans=ts)
    return {
        "name": name,
        "inputs": inputs,
        "units": units,
        "backbone_units": backbone_units,
        "backbone_layers": backbone_layers,
        "mode": mode,
        "weights": {k: v.tolist() for k, v in rnn.state_dict().items()},
        "x": x[0].tolist(),
        "timespans": ts[0, :, 0].tolist() if spans else None,
        "outputs": y[0].tolist(),
        "final": h[0].tolist(),
    }


def main():
    cases = [
        case("default", 23, 16, 32, 1, "default", 12, True, 0),
        case("no_gate", 5, 8, 16, 2, "no_gate", 6, False, 1),
    ]
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps({"ncps": "1.0.1", "torch": torch.__version__, "cases": cases}))
    print(f"wrote {OUT}")
    for c in cases:
        print(c["name"], sorted(c["weights"].keys()))


if __name__ == "__main__":
    main()
