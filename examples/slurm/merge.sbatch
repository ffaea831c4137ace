#!/usr/bin/env bash
# Join the shards' tables into the study's table once every array task has finished
# (submit.sh makes it depend on the array: --dependency=afterok:ARRAY_JOB).
#SBATCH --job-name=shoulderlab-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=1G
#SBATCH --time=00:10:00
#SBATCH --output=logs/%x-%j.out
set -euo pipefail

PARTS="${PARTS:-parts}"
OUT="${OUT:-study.csv}"
SHOULDERLAB="${SHOULDERLAB:-shoulderlab}"
# merge refuses a missing, doubled or foreign shard, so a failed task shows here.
"$SHOULDERLAB" study merge "$PARTS"/part-*.csv --out "$OUT" --force
