#!/usr/bin/env bash
# One shard of a ShoulderLab study per task of a Slurm job array (examples/slurm/README.md).
# Submitted by submit.sh, which sets SHARDS and the array 0..SHARDS-1; run by hand (outside
# Slurm) it takes SLURM_ARRAY_TASK_ID and SHARDS from the environment, as the test does.
#SBATCH --job-name=shoulderlab-study
#SBATCH --cpus-per-task=2
#SBATCH --mem=1G
#SBATCH --time=02:00:00
#SBATCH --output=logs/%x-%A_%a.out
set -euo pipefail

K="${SLURM_ARRAY_TASK_ID:?run as a job array task (sbatch --array=0-N-1) or set SLURM_ARRAY_TASK_ID}"
N="${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?set SHARDS to the number of array tasks}}"
PARTS="${PARTS:-parts}"
SHOULDERLAB="${SHOULDERLAB:-shoulderlab}"
# The study's own threads: as many as the task was given cores.
export RAYON_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"

mkdir -p "$PARTS"
# STUDY_ARGS: the study's arguments, the same in every task (e.g. "--population 1000 --seed 1"
# or "--subjects male-mean,female-mean --thetas 1,0.7"); --force: a task run again replaces its
# own part.
# Exit status 1: finished, with frames not solved (the table's infeasible_frames says which):
# the part is complete, so the task succeeded.
rc=0
# shellcheck disable=SC2086
"$SHOULDERLAB" study ${STUDY_ARGS:-} --shard "$K/$N" --out "$PARTS/part-$K.csv" --force || rc=$?
if [ "$rc" -gt 1 ]; then exit "$rc"; fi
