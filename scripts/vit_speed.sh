#!/usr/bin/env bash
# Issue 18's speed comparison in one run: the criterion benchmark of the
# allocation-free ViT forward (one core), then vit-pytorch on one PyTorch
# thread on the same machine, and the ratios. Needs torch and
# vit-pytorch==1.26.14 for $PYTHON (default python3).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo bench -p gentlegrip-benches --bench vit -- --noplot
target_dir=$(cargo metadata --format-version 1 --no-deps | "${PYTHON:-python3}" -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')
"${PYTHON:-python3}" scripts/vit_step_timing.py --criterion "$target_dir/criterion/vit"
