#!/usr/bin/env bash
# The cluster tier (issue 13): a real Slurm (slurm_local.sh: munged, slurmctld, slurmd on
# localhost) runs configs/quickstart.toml as written in scripts/: the MPI job
# (slurm_campaign.sbatch, srun --mpi=pmix) and the job array (slurm_array.sbatch, --shard),
# and checks every case ran exactly once and post equals a single-process run, table for
# table; srun without PMI wire-up is refused; a job cancelled mid-run and resubmitted resumes
# to the same results. Exit 77 (ctest: skipped) where the daemons cannot start.
#   tests/cluster/test_cluster.sh DICAMP_EXE
set -euo pipefail
exe=$(realpath "${1:?usage: test_cluster.sh path/to/dicamp}")
src=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/dicamp-cluster-XXXXXX")
slurm="$src/tests/cluster/slurm_local.sh"
trap '"$slurm" stop "$work/slurm"; rm -rf "$work"' EXIT
set +e
env_line=$("$slurm" start "$work/slurm")
rc=$?
set -e
if [ $rc -ne 0 ]; then echo "$env_line"; exit "$rc"; fi
eval "$env_line"
export DICAMP_EXE="$exe"
cd "$work"
cp -r "$src/configs" configs
fail() { echo "FAILED: $*" >&2; exit 1; }
# The quick-start campaign with 30 s records instead of its 120 s: this tier is about the
# scripts, the launch and the resume, not the demo's numbers (5 runs of it here).
sed -i 's/^duration_s = .*/duration_s = 30.0/' configs/quickstart.toml
cases=$("$exe" plan configs/quickstart.toml --no-calibrate |
  sed -n 's/^combinations [0-9]*, distinct cases \([0-9]*\),.*/\1/p')
[ -n "$cases" ] || fail "dicamp plan configs/quickstart.toml printed no case count"

# Every case of folder(s) done exactly once: (done, attempts>1) counts from the stores.
once() {
  /usr/bin/python3 - "$@" <<'PY'
import sqlite3, sys
done = rerun = 0
for d in sys.argv[1:]:
    db = sqlite3.connect(f"file:{d}/campaign.sqlite?mode=ro", uri=True)
    for status, attempts in db.execute("SELECT status, attempts FROM cases WHERE in_plan = 1"):
        done += status == "done"
        rerun += attempts != 1
print(done, rerun)
PY
}
# The CSV and SVG tables of a post set, as one checksum.
tables() { (cd "$1" && cat $(ls | grep -E '\.(csv|svg)$' | sort) | md5sum); }
wait_job() {  # sbatch --parsable output -> waits, then the job's state(s)
  local id=$1
  for _ in $(seq 1 600); do
    squeue -h -j "$id" 2>/dev/null | grep -q . || break
    sleep 1
  done
}

echo "== reference: one process"
"$exe" run configs/quickstart.toml --out ref -j 2 >ref.log
"$exe" post ref --config configs/post_quickstart.toml >/dev/null
ref=$(tables ref/post)

echo "== srun without PMI wire-up is refused"
set +e
srun --mpi=none -n 2 --overlap "$exe" run configs/quickstart.toml --out nopmi -j 1 >nopmi.log 2>&1
set -e
grep -q "without MPI wire-up" nopmi.log || fail "srun --mpi=none: $(cat nopmi.log)"
[ ! -e nopmi/campaign.sqlite ] || fail "srun --mpi=none wrote a store"

echo "== the MPI job (scripts/slurm_campaign.sbatch), narrowed to this node"
job=$(sbatch --parsable --nodes=1 --ntasks=2 --ntasks-per-node=2 --cpus-per-task=1 --time=10 \
  --output=mpi-%j.log "$src/scripts/slurm_campaign.sbatch" configs/quickstart.toml out_mpi)
wait_job "$job"
grep -q "on 2 ranks" mpi-"$job".log || fail "MPI job: $(cat mpi-"$job".log)"
read -r done rerun < <(once out_mpi)
[ "$done" = "$cases" ] && [ "$rerun" = 0 ] || fail "MPI job: $done done, $rerun cases not run exactly once"
"$exe" post out_mpi --config configs/post_quickstart.toml >/dev/null
[ "$(tables out_mpi/post)" = "$ref" ] || fail "MPI job: post differs from the single-process run"

echo "== the job array (scripts/slurm_array.sbatch), 3 shards"
job=$(sbatch --parsable --array=0-2 --cpus-per-task=1 --time=10 --output=arr-%A_%a.log \
  "$src/scripts/slurm_array.sbatch" configs/quickstart.toml out_arr 3)
wait_job "$job"
read -r done rerun < <(once out_arr/shard-0 out_arr/shard-1 out_arr/shard-2)
[ "$done" = "$cases" ] && [ "$rerun" = 0 ] || fail "array: $done done, $rerun not run exactly once ($(cat arr-*.log))"
"$exe" post out_arr/shard-0 out_arr/shard-1 out_arr/shard-2 --config configs/post_quickstart.toml --out arr_post >/dev/null
[ "$(tables arr_post/post)" = "$ref" ] || fail "array: post differs from the single-process run"

echo "== scancel mid-run, resubmit: resumes to the same results"
job=$(sbatch --parsable --nodes=1 --ntasks=2 --ntasks-per-node=2 --cpus-per-task=1 --time=10 \
  --output=cancel-%j.log "$src/scripts/slurm_campaign.sbatch" configs/quickstart.toml out_cancel)
for _ in $(seq 1 300); do
  n=$(find out_cancel/cases -name '*.h5' 2>/dev/null | grep -vc '\.tmp-' || true)
  [ "$n" -ge 8 ] && break
  sleep 0.1
done
scancel "$job"
wait_job "$job"
read -r done_before _ < <(once out_cancel)
[ "$done_before" -lt "$cases" ] || echo "note: the job finished before scancel reached it"
job=$(sbatch --parsable --nodes=1 --ntasks=2 --ntasks-per-node=2 --cpus-per-task=1 --time=10 \
  --output=resume-%j.log "$src/scripts/slurm_campaign.sbatch" configs/quickstart.toml out_cancel)
wait_job "$job"
read -r done _ < <(once out_cancel)
[ "$done" = "$cases" ] || fail "resubmitted: $done of $cases done ($(cat resume-"$job".log))"
"$exe" post out_cancel --config configs/post_quickstart.toml >/dev/null
[ "$(tables out_cancel/post)" = "$ref" ] || fail "resubmitted: post differs from the single-process run"
echo "cluster tier: passed (cancelled after $done_before of $cases cases, resumed to the same tables)"
