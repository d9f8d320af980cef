#!/bin/bash
# headclone batch as a Slurm job array: each array task converts its shard of the inputs into one
# shared output folder (`--shard auto` reads SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT).
# docs/range_scans.md has the whole procedure; tools/slurm_check.sh runs it on a one-node cluster.
#
#   sbatch --array=0-15 deploy/slurm/headclone-batch.sbatch OUT INPUTS... [batch options]
#   headclone batch --merge OUT      # when every task has ended: OUT/batch.json, batch-rerun.txt
#
# A task that failed, was cancelled or hit its time limit is resubmitted alone with the number
# of shards (an array of one task does not know the others'); --resume makes it convert only what
# its shard has left:
#
#   sbatch --array=5 --export=ALL,HEADCLONE_SHARDS=16 deploy/slurm/headclone-batch.sbatch OUT ...
#
# The array's ids must be 0..N-1 (`--array=0-15`, any %limit); other ids are refused (exit 2).
# Each task converts --cpus-per-task scans at once and keeps to that many cores. HEADCLONE names
# the binary (default: headclone on PATH). scancel or the time limit sends SIGTERM: the scans
# being converted finish, the rest stay pending in OUT/batch-shard-I-of-N.json (exit 143).
#
#SBATCH --job-name=headclone-batch
#SBATCH --cpus-per-task=2
#SBATCH --output=headclone-batch-%A_%a.log
set -euo pipefail
out="${1:?usage: sbatch --array=0-(N-1) headclone-batch.sbatch OUT INPUTS... [batch options]}"
shift
exec "${HEADCLONE:-headclone}" batch "$@" --out "$out" --resume -j "${SLURM_CPUS_PER_TASK:-1}" \
  --shard auto ${HEADCLONE_SHARDS:+--shard-count "$HEADCLONE_SHARDS"}
