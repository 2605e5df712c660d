#!/usr/bin/env bash
# Example Slurm job array without MPI: shard $SLURM_ARRAY_TASK_ID of N, one folder (and SQLite
# store) per shard, each task one node's cores.
#   sbatch --array=0-7 scripts/slurm_array.sbatch configs/probe_fatigue.toml /shared/out/pf 8
#   dicamp post /shared/out/pf/shard-{0..7} --config configs/post_probe_fatigue.toml --out /shared/out/pf
# The partition depends on the case ids alone (FNV-1a of the id modulo N), so a requeued or
# resubmitted task (`scontrol requeue <job>_<i>`, or the same sbatch line) resumes its own
# cases only. A folder holds one shard: another --shard on it is refused (exit 2).
#SBATCH --job-name=dicamp-shard
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=32
#SBATCH --time=24:00:00
#SBATCH --signal=TERM@120            # SIGTERM two minutes before the limit: a clean stop
#SBATCH --requeue
#SBATCH --output=dicamp-%A_%a.log
set -euo pipefail
campaign=${1:?usage: sbatch --array=0-N-1 slurm_array.sbatch campaign.toml out_dir N}
out=${2:?usage: sbatch --array=0-N-1 slurm_array.sbatch campaign.toml out_dir N}
shards=${3:?usage: sbatch --array=0-N-1 slurm_array.sbatch campaign.toml out_dir N}
exe=${DICAMP_EXE:-build/release/dicamp}
i=${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=0-$((shards - 1)) ...}
"$exe" run "$campaign" --out "$out/shard-$i" --shard "$i/$shards" --jobs "${SLURM_CPUS_PER_TASK}"
