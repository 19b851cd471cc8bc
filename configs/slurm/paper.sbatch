#!/usr/bin/env bash
# The paper sweep as a Slurm job array: each task runs one deterministic shard
# (`hairbench sweep` reads SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT), then
# one dependent job merges them. Submit from the repository root:
#
#   mkdir -p results/paper && sbatch --array=0-7 configs/slurm/paper.sbatch   # 8 shards
#   sbatch --dependency=afterok:<JOBID> --wrap \
#     "build/bin/hairbench merge results/paper/shard-*-of-8 --out results/paper/merged"
#
# A shard killed by its time limit is completed by resubmitting the same task:
# --resume runs only the builds its folder lacks. Every task should run on the
# same node type: `merge` refuses rows of different hosts unless --mixed-hosts
# (timings of different machines do not compare), so for one table either
# pin a node (--nodelist) or merge with --mixed-hosts and compare within hosts.
#SBATCH --job-name=hairbench-paper
#SBATCH --cpus-per-task=16
#SBATCH --mem=24G
#SBATCH --time=04:00:00
#SBATCH --exclusive
#SBATCH --output=results/paper/slurm-%A_%a.log
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
n=${SLURM_ARRAY_TASK_COUNT:?submit with --array}
k=$(( SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0} ))
out=results/paper/shard-$k-of-$n
resume=(); [ -d "$out" ] && resume=(--resume)
exec build/bin/hairbench sweep configs/paper.json --out "$out" "${resume[@]}"
