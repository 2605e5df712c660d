#!/usr/bin/env bash
# Example Slurm batch job: one campaign over several nodes with MPI.
#   sbatch scripts/slurm_campaign.sbatch configs/probe_fatigue.toml /shared/out/probe_fatigue
# Rank 0 owns the SQLite store and hands out cases; every rank (rank 0 too) runs cases with TBB
# on its node's cores and writes its results into the shared output folder. A killed job (time limit,
# node failure) aborts all ranks: resubmit the same job and it resumes from the store.
#SBATCH --job-name=dicamp-campaign
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1          # one rank per node; threads come from --cpus-per-task
#SBATCH --cpus-per-task=32
#SBATCH --time=24:00:00
#SBATCH --signal=TERM@120            # SIGTERM two minutes before the limit: a clean stop
#SBATCH --output=dicamp-%j.log
set -euo pipefail
campaign=${1:?usage: sbatch slurm_campaign.sbatch campaign.toml out_dir}
out=${2:?usage: sbatch slurm_campaign.sbatch campaign.toml out_dir}
exe=${DICAMP_EXE:-build/release/dicamp}
# Every rank runs cases, rank 0 too (it also owns the store and hands out ids in chunks; its
# dispatching thread sleeps between requests: ~60-90 us of CPU per case, bench_dispatch).
# --mpi=pmix: Debian's OpenMPI joins srun's tasks through PMIx only (without it every task would be
# a campaign alone, which dicamp refuses).
srun --mpi=pmix "$exe" run "$campaign" --out "$out" --jobs "${SLURM_CPUS_PER_TASK}"
# Or with OpenMPI's launcher (--bind-to none: its default pins a rank and all its threads to one
# core): mpirun -np "$SLURM_NTASKS" --bind-to none "$exe" run "$campaign" --out "$out" --jobs "$SLURM_CPUS_PER_TASK"
