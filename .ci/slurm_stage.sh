#!/usr/bin/env bash
# CI cluster stage: the workflow on a real single-node SLURM through Snakemake's SLURM
# executor plugin and the shipped profile (workflow/profiles/slurm), run as root on Debian 12.
#
#   1. install SLURM and munge from Debian's packages (if missing) and start a cluster on
#      loopback (.ci/slurm_cluster.sh); pip install -e '.[slurm]' into the active venv
#      (a fresh one under the scratch directory when none is active);
#   2. run config/smoke.yaml locally (-j2) and through the SLURM profile;
#   3. check that every evaluation job ran as its own SLURM job and that both runs made
#      the same results bit for bit (.ci/check_slurm_run.py);
#   4. failure test: .ci/slurm_fail.yaml (a study whose evaluations fail at run time)
#      through the profile must exit non-zero within its bound, naming the failed samples;
#   5. stop every daemon it started, by PID, also on failure or interruption (trap).
#
# Every Snakemake call is bounded by `timeout -k`. BDPD_SLURM_ACCOUNTING=1 runs the same
# stage on a cluster with job accounting (MariaDB + slurmdbd) and the profile's one
# accounting key switched to sacct. BDPD_SLURM_KEEP=1 keeps the scratch directory.
set -euo pipefail
REPO=$(cd "$(dirname "$0")/.." && pwd)
cd "$REPO"
T0=$SECONDS
ACCOUNTING=${BDPD_SLURM_ACCOUNTING:-0}

say() { echo "slurm stage [$((SECONDS - T0))s]: $*" >&2; }
fail() {
  say "FAILED: $*"
  exit 1
}

WORK=$(mktemp -d "${TMPDIR:-/tmp}/bdpd-slurm.XXXXXX")
chmod 755 "$WORK"
CLUSTER="$WORK/cluster"

# Snakemake runs go to the background and the script `wait`s for them: bash runs a trap
# only between commands, and `wait` is the one that a signal interrupts at once.
CHILDREN=() # PIDs of the `timeout` wrappers still running
cleanup() {
  local status=$? pid
  trap - EXIT INT TERM
  for pid in "${CHILDREN[@]}"; do # TERM to timeout is passed on to Snakemake, KILL 20 s later
    kill -TERM "$pid" 2>/dev/null || true
  done
  for pid in "${CHILDREN[@]}"; do
    wait "$pid" 2>/dev/null || true
  done
  bash "$REPO/.ci/slurm_cluster.sh" down "$CLUSTER" || status=1
  if [ "${BDPD_SLURM_KEEP:-0}" = 1 ] || [ "$status" -ne 0 ]; then
    say "scratch directory kept: $WORK"
  else
    rm -rf "$WORK"
  fi
  say "done in $((SECONDS - T0)) s, exit $status"
  exit "$status"
}
trap cleanup EXIT
trap 'say "interrupted"; exit 130' INT TERM

# --- 1. cluster and Python environment ---------------------------------------------
bash .ci/slurm_cluster.sh up "$CLUSTER"
export SLURM_CONF="$CLUSTER/etc/slurm.conf"
say "cluster up"

if [ -z "${VIRTUAL_ENV:-}" ]; then
  python3 -m venv "$WORK/venv"
  # shellcheck disable=SC1091
  source "$WORK/venv/bin/activate"
  timeout -k 10 300 python -m pip install --quiet --upgrade pip
fi
timeout -k 10 600 python -m pip install --quiet -e '.[slurm]'
say "installed $(python -m pip list 2>/dev/null | grep -Ei '^snakemake(-executor-plugin-slurm)? ' | tr -s ' ' | paste -sd ',')"

# --- 2. the same config, locally and on the cluster ------------------------------------
SMOKE="$REPO/config/smoke.yaml"
PROFILE_ARGS=(--profile workflow/profiles/slurm)
# CI only: first status check 2 s after submission instead of the profile's 20 s
PROFILE_ARGS+=(--slurm-init-seconds-before-status-checks 2)
if [ "$ACCOUNTING" = 1 ]; then
  PROFILE_ARGS+=(--slurm-status-command sacct)
fi

start() { # start LIMIT_S LOGFILE ARGS...: one bounded Snakemake run in the background
  local limit=$1 logfile=$2
  shift 2
  timeout -k 20 "$limit" python -m snakemake -s "$REPO/Snakefile" "$@" >"$logfile" 2>&1 &
  STARTED=$!
  CHILDREN+=("$STARTED")
}

finish() { # finish PID: its exit status in $status
  status=0
  wait "$1" || status=$?
  local keep=() pid
  for pid in "${CHILDREN[@]}"; do [ "$pid" = "$1" ] || keep+=("$pid"); done
  CHILDREN=("${keep[@]}")
}

smk() { # smk LIMIT_S LOGFILE ARGS...: a bounded Snakemake run; exit status in $status
  start "$@"
  finish "$STARTED"
}

mkdir -p "$WORK/local" "$WORK/slurm" "$WORK/fail"
# The local reference run shares the two cores with the cluster run, whose jobs leave
# them idle between status checks; it runs in the background (its PID is ours to stop).
say "local run of config/smoke.yaml (-j2), in the background"
start 600 "$WORK/local.log" -d "$WORK/local" -j2 all --configfile "$SMOKE"
LOCAL_PID=$STARTED

say "SLURM run of config/smoke.yaml (${PROFILE_ARGS[*]})"
t=$SECONDS
smk 600 "$WORK/slurm.log" "${PROFILE_ARGS[@]}" -d "$WORK/slurm" all --configfile "$SMOKE"
if [ "$status" -ne 0 ]; then
  tail -n 60 "$WORK/slurm.log" >&2
  case "$status" in 124 | 137) fail "SLURM run timed out (exit $status)" ;; esac
  fail "SLURM run failed (exit $status)"
fi
say "SLURM run done in $((SECONDS - t))s: $(grep -c 'has been submitted with SLURM jobid' "$WORK/slurm.log") SLURM jobs"
finish "$LOCAL_PID"
if [ "$status" -ne 0 ]; then
  tail -n 40 "$WORK/local.log" >&2
  fail "local run failed (exit $status)"
fi
say "local run done"

# --- 3. every evaluation a SLURM job, results bit for bit ------------------------------
python .ci/check_slurm_run.py "$WORK/local" "$WORK/slurm" || fail "SLURM run differs from the local run"

# --- 4. a deliberately failing job ends the run with a clear message --------------------
say "failure test: .ci/slurm_fail.yaml through the profile"
t=$SECONDS
smk 180 "$WORK/fail.log" "${PROFILE_ARGS[@]}" -d "$WORK/fail" results/fail_sobol/sobol.nc \
  --configfile "$REPO/.ci/slurm_fail.yaml"
elapsed=$((SECONDS - t))
case "$status" in
0) fail "the failing run exited 0" ;;
124 | 137) fail "the failing run hung: killed by timeout after ${elapsed}s" ;;
esac
grep -q "Error in rule sobol" "$WORK/fail.log" || fail "no 'Error in rule sobol' in $WORK/fail.log"
grep -q "submitted with SLURM jobid" "$WORK/fail.log" || fail "the failing run submitted no SLURM job"
msg=$(grep -m1 -o "output [a-z_]* is NaN/inf for [0-9]* sample(s): [^;]*" "$WORK/fail.log" || true)
[ -n "$msg" ] || fail "the failed samples are not named in $WORK/fail.log"
say "failure test: exit $status after ${elapsed}s; message: $msg"

say "PASSED"
