"""One 224 x 224 frame through vit-pytorch's small-dataset ViT at paper 002's
size (patch 32, dim 128, depth 6, 16 heads of 64), on one PyTorch thread:
the reference for `cargo bench -p gentlegrip-benches --bench vit`.

    pip install vit-pytorch==1.26.14 torch
    python3 scripts/vit_step_timing.py

`scripts/vit_speed.sh` runs the criterion benchmark, then this script with
`--criterion target/criterion/vit`, which also reads criterion's medians for
the same two widths and prints each ratio (PyTorch's median over ours).
"""

import argparse
import json
import pathlib
import time

import torch
from vit_pytorch.vit_for_small_dataset import ViT


def criterion_median_ms(folder, mlp_dim):
    """Criterion's median of `forward-224-mlp{mlp_dim}` in ms, or None."""
    path = pathlib.Path(folder) / f"forward-224-mlp{mlp_dim}" / "new" / "estimates.json"
    if not path.exists():
        return None
    return json.loads(path.read_text())["median"]["point_estimate"] / 1e6


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--criterion", help="criterion's folder of the `vit` group")
    args = parser.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(0)
    image = torch.rand(1, 3, 224, 224)
    for mlp_dim in (2048, 256):
        model = ViT(image_size=224, patch_size=32, num_classes=2, dim=128, depth=6,
                    heads=16, dim_head=64, mlp_dim=mlp_dim, dropout=0.1, emb_dropout=0.1).eval()
        with torch.inference_mode():
            for _ in range(20):
                model(image)
            times = []
            for _ in range(200):
                t = time.perf_counter()
                model(image)
                times.append(time.perf_counter() - t)
        times.sort()
        median, fastest = 1e3 * times[len(times) // 2], 1e3 * times[0]
        print(f"vit-pytorch, torch {torch.__version__}, 1 thread, mlp_dim {mlp_dim}: "
              f"median {median:.2f} ms, min {fastest:.2f} ms")
        ours = criterion_median_ms(args.criterion, mlp_dim) if args.criterion else None
        if ours is not None:
            print(f"  gentlegrip (criterion median) {ours:.2f} ms: {median / ours:.2f}x "
                  f"PyTorch's median, {fastest / ours:.2f}x its fastest")


if __name__ == "__main__":
    main()
