"""Parity fixture for libs/vit: vit-pytorch's small-dataset ViT (shifted-patch
tokenisation + locality self-attention, the architecture of paper 002 §4)
at a small size, its weights, two input images and its logits.

    pip install vit-pytorch==1.26.14 torch
    python3 scripts/vit_fixtures.py > libs/vit/tests/fixtures/vit-small.json

Weights are written in PyTorch's layout (Linear: [out, in]); the Rust test
transposes where burn's layout differs.
"""

import json
import sys

import torch
from vit_pytorch.vit_for_small_dataset import ViT

CONFIG = dict(
    image_size=16,
    patch_size=4,
    num_classes=2,
    dim=16,
    depth=2,
    heads=2,
    dim_head=8,
    mlp_dim=32,
    channels=3,
)


def main():
    torch.manual_seed(7)
    model = ViT(**CONFIG, dropout=0.0, emb_dropout=0.0).eval()
    # Non-trivial norms and temperatures, so a wrong reading of them shows.
    with torch.no_grad():
        for name, p in model.named_parameters():
            if name.endswith("norm.weight") or ".0.weight" in name and p.dim() == 1:
                p.uniform_(0.5, 1.5)
            elif p.dim() == 1 and "bias" in name:
                p.uniform_(-0.2, 0.2)
            elif name.endswith("temperature"):
                p.fill_(float(torch.log(torch.tensor(8 ** -0.5))) + 0.3)
    images = torch.rand(2, 3, CONFIG["image_size"], CONFIG["image_size"])
    with torch.no_grad():
        tokens = model.to_patch_embedding(images)
        logits = model(images)
    out = {
        "source": "vit-pytorch 1.26.14, vit_pytorch.vit_for_small_dataset.ViT, torch.manual_seed(7)",
        "config": CONFIG,
        "weights": {k: v.detach().tolist() for k, v in model.state_dict().items()},
        "images": images.tolist(),
        "tokens": tokens.tolist(),
        "logits": logits.tolist(),
    }
    json.dump(out, sys.stdout, separators=(",", ":"))


if __name__ == "__main__":
    main()
