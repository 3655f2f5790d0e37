#!/usr/bin/env bash
# Renders the learned detector's training set and trains models/detector.pt from scratch
# (models/training/README.md). Usage: models/training/train.sh DATA_DIR [MODEL.pt]
# A rerun reuses the rendered datasets and resumes training from MODEL.pt.checkpoint.
set -euo pipefail
cd "$(dirname "$0")/../.."
data=${1:?usage: models/training/train.sh DATA_DIR [MODEL.pt]}
model=${2:-models/detector.pt}
semroad=./build/bin/semroad
worlds=(train_a train_b train_c train_d)
for w in "${worlds[@]}"; do
  if [ ! -f "$data/$w/.complete" ]; then
    "$semroad" simulate "models/training/$w.yaml" --out "$data/$w"
    touch "$data/$w/.complete"
  fi
done
dirs=$(printf "$data/%s," "${worlds[@]}")
"$semroad" train-detector --data "${dirs%,}" --out "$model" --iterations 7500 --batch 8 \
  --threads 2 --seed 1
