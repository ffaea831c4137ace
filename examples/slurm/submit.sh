#!/usr/bin/env bash
# Submit a ShoulderLab study as a Slurm job array of SHARDS tasks and the merge after it.
#   SHARDS=16 STUDY_ARGS="--population 1000 --seed 1" OUT=study.csv ./submit.sh
set -euo pipefail
cd "$(dirname "$0")"
SHARDS="${SHARDS:-16}"
export SHARDS STUDY_ARGS="${STUDY_ARGS:-}" PARTS="${PARTS:-parts}" OUT="${OUT:-study.csv}"
mkdir -p logs
array=$(sbatch --parsable --array=0-$((SHARDS - 1)) --export=ALL study-shard.sbatch)
sbatch --dependency=afterok:"$array" --export=ALL merge.sbatch
echo "submitted array job $array (${SHARDS} shards) and its merge into $OUT"
