"""One 224 x 224 frame through vit-pytorch's small-dataset ViT at paper 002's
size (patch 32, dim 128, depth 6, 16 heads of 64), on one PyTorch thread:
the reference for `cargo bench -p gentlegrip-benches --bench vit`.

    pip install vit-pytorch==1.26.14 torch
    python3 scripts/vit_step_timing.py
"""

import time

import torch
from vit_pytorch.vit_for_small_dataset import ViT


def main():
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
        print(f"vit-pytorch, torch {torch.__version__}, 1 thread, mlp_dim {mlp_dim}: "
              f"median {1e3 * times[len(times) // 2]:.2f} ms, min {1e3 * times[0]:.2f} ms")


if __name__ == "__main__":
    main()
