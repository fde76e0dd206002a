#!/usr/bin/env bash
# A throw-away single-node SLURM cluster on loopback, from Debian 12's packages, as root,
# without systemd (the recipe measured in shared/docs/slurm.md).
#
#   bash .ci/slurm_cluster.sh up   WORK   # install if missing, start munged, slurmctld, slurmd
#   bash .ci/slurm_cluster.sh down WORK   # cancel its jobs, stop its daemons by PID
#
# WORK is a scratch directory that holds the whole cluster (config, keys, state, logs) and
# WORK/pids, one "name pid" line per daemon started; `down` stops exactly those, in reverse
# order. Afterwards `export SLURM_CONF=WORK/etc/slurm.conf` to use the cluster.
# BDPD_SLURM_ACCOUNTING=1 also starts MariaDB and slurmdbd, so that `sacct` works.
#
# /etc/slurm/slurm.conf must point at the config too: the executor plugin's in-job `srun`
# drops SLURM_CONF from its environment. `up` makes it a symlink (an existing file there is
# kept as WORK/slurm.conf.orig and put back by `down`). Ports 6817/6818 (6819, 3306 with
# accounting) on 127.0.0.1 must be free.
set -euo pipefail

cmd=${1:?usage: slurm_cluster.sh up|down WORK}
WORK=${2:?usage: slurm_cluster.sh up|down WORK}
ACCOUNTING=${BDPD_SLURM_ACCOUNTING:-0}
CONF_LINK=/etc/slurm/slurm.conf

log() { echo "slurm_cluster: $*" >&2; }

wait_for() { # wait_for SECONDS DESCRIPTION COMMAND...: poll every 0.2 s
  local limit=$1 what=$2
  shift 2
  local i
  for ((i = 0; i < limit * 5; i++)); do
    if "$@" >/dev/null 2>&1; then return 0; fi
    sleep 0.2
  done
  log "timed out after ${limit}s waiting for $what"
  return 1
}

port_open() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }

record() { # record NAME PIDFILE: once the daemon has written its pid file
  wait_for 20 "$1 to write $2" test -s "$2"
  echo "$1 $(cat "$2")" >>"$WORK/pids"
}

down() {
  [ -f "$WORK/pids" ] || return 0
  local conf="$WORK/etc/slurm.conf" name pid i
  if grep -q '^slurmctld ' "$WORK/pids" && [ -f "$conf" ]; then
    # jobs of this cluster only (SLURM_CONF is ours): no slurmstepd may outlive it
    SLURM_CONF=$conf timeout -k 2 10 scancel --full --quiet --user="$(id -un)" 2>/dev/null || true
    for ((i = 0; i < 50; i++)); do
      [ -z "$(SLURM_CONF=$conf timeout -k 2 5 squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  for name in slurmd slurmctld slurmdbd mariadbd munged; do
    pid=$(awk -v n="$name" '$1 == n {print $2}' "$WORK/pids")
    [ -n "$pid" ] || continue
    kill "$pid" 2>/dev/null || continue
    for ((i = 0; i < 100; i++)); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    if kill -0 "$pid" 2>/dev/null; then
      log "$name ($pid) did not stop on TERM, sending KILL"
      kill -9 "$pid" 2>/dev/null || true
    fi
  done
  if [ -L "$CONF_LINK" ] && [ "$(readlink "$CONF_LINK")" = "$conf" ]; then
    rm -f "$CONF_LINK"
  fi
  if [ -f "$WORK/slurm.conf.orig" ]; then
    mv "$WORK/slurm.conf.orig" "$CONF_LINK"
  fi
  : >"$WORK/pids"
  log "stopped"
}

up() {
  if [ "$(id -u)" != 0 ]; then
    log "must run as root (the daemons run as root, jobs too)"
    exit 1
  fi
  local p
  for p in 6817 6818; do
    if port_open "$p"; then
      log "port $p on 127.0.0.1 is in use: another SLURM is running here; stop it first"
      exit 1
    fi
  done
  local pkgs="slurmctld slurmd slurm-client munge"
  [ "$ACCOUNTING" = 1 ] && pkgs="$pkgs slurmdbd mariadb-server"
  # shellcheck disable=SC2086
  if ! dpkg -s $pkgs >/dev/null 2>&1; then
    log "installing $pkgs"
    timeout -k 10 300 apt-get update -qq
    # shellcheck disable=SC2086
    DEBIAN_FRONTEND=noninteractive timeout -k 10 600 \
      apt-get install -y -qq --no-install-recommends $pkgs >/dev/null
  fi

  local host mem cpus
  host=$(hostname -s)
  mem=$(($(free -m | awk '/^Mem:/{print $2}') * 8 / 10))
  cpus=$(nproc)
  mkdir -p "$WORK"
  rm -rf "$WORK"/{etc,munge,state,spool,log,run,mysql}
  mkdir -p "$WORK"/{etc,munge,state,spool,log,run}
  chmod 755 "$WORK" "$WORK/munge" # munged wants its socket dir world-executable
  : >"$WORK/pids"

  # munge: own key, socket, pid, log and seed, nothing under /etc or /run
  mungekey -c -k "$WORK/munge/munge.key"
  munged --socket="$WORK/munge/munge.socket.2" --key-file="$WORK/munge/munge.key" \
    --pid-file="$WORK/munge/munged.pid" --log-file="$WORK/log/munged.log" \
    --seed-file="$WORK/munge/munged.seed"
  record munged "$WORK/munge/munged.pid"

  local acct="AccountingStorageType=accounting_storage/none"
  if [ "$ACCOUNTING" = 1 ]; then
    for p in 3306 6819; do
      if port_open "$p"; then
        log "port $p on 127.0.0.1 is in use; accounting needs it"
        exit 1
      fi
    done
    mkdir -p "$WORK/mysql"
    chown mysql:mysql "$WORK/mysql"
    mariadb-install-db --user=mysql --datadir="$WORK/mysql" --skip-test-db \
      --auth-root-authentication-method=socket >"$WORK/log/mariadb-install.log" 2>&1
    nohup mariadbd --no-defaults --user=mysql --datadir="$WORK/mysql" \
      --socket="$WORK/mysql/mysqld.sock" --bind-address=127.0.0.1 --port=3306 \
      --pid-file="$WORK/mysql/mariadbd.pid" --log-error="$WORK/log/mariadbd.log" \
      </dev/null >/dev/null 2>&1 &
    echo "mariadbd $!" >>"$WORK/pids"
    wait_for 20 mariadbd mariadb-admin --no-defaults -S "$WORK/mysql/mysqld.sock" ping
    mariadb --no-defaults -S "$WORK/mysql/mysqld.sock" -e "
      CREATE DATABASE slurm_acct_db;
      CREATE USER 'slurm'@'127.0.0.1' IDENTIFIED BY 'slurmpw';
      GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1';"
    cat >"$WORK/etc/slurmdbd.conf" <<DBD
AuthType=auth/munge
AuthInfo=socket=$WORK/munge/munge.socket.2
DbdHost=$host
DbdAddr=127.0.0.1
DbdPort=6819
SlurmUser=root
LogFile=$WORK/log/slurmdbd.log
PidFile=$WORK/run/slurmdbd.pid
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=3306
StorageUser=slurm
StoragePass=slurmpw
StorageLoc=slurm_acct_db
DBD
    chmod 600 "$WORK/etc/slurmdbd.conf"
    # slurmdbd has no -f: it reads slurmdbd.conf beside $SLURM_CONF
    SLURM_CONF="$WORK/etc/slurm.conf" slurmdbd
    wait_for 20 "slurmdbd on port 6819" port_open 6819
    record slurmdbd "$WORK/run/slurmdbd.pid"
    # the DBD connection ignores AuthInfo: AccountingStoragePass names the munge socket
    acct="AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=127.0.0.1
AccountingStoragePort=6819
AccountingStoragePass=$WORK/munge/munge.socket.2"
  fi

  # MinJobAge: slurmctld forgets a finished job after that many seconds (default 300).
  # squeue-based status checks need it >= 3 x the plugin's first-check delay, and the
  # stage's check asks `scontrol show job` about every evaluation job after the run,
  # so keep them for an hour.
  cat >"$WORK/etc/slurm.conf" <<CONF
ClusterName=ci
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$WORK/munge/munge.socket.2
CredType=cred/munge
SlurmctldPort=6817
SlurmdPort=6818
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/run/slurmctld.pid
SlurmdPidFile=$WORK/run/slurmd.pid
SlurmctldLogFile=$WORK/log/slurmctld.log
SlurmdLogFile=$WORK/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
$acct
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=3600
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  mkdir -p /etc/slurm
  if [ -e "$CONF_LINK" ] || [ -L "$CONF_LINK" ]; then
    mv "$CONF_LINK" "$WORK/slurm.conf.orig"
  fi
  ln -s "$WORK/etc/slurm.conf" "$CONF_LINK"
  export SLURM_CONF="$WORK/etc/slurm.conf"

  slurmctld -f "$SLURM_CONF"
  record slurmctld "$WORK/run/slurmctld.pid"
  slurmd -f "$SLURM_CONF"
  record slurmd "$WORK/run/slurmd.pid"
  node_idle() { sinfo -h -o %t | grep -qx idle; }
  wait_for 30 "node $host idle" node_idle
  timeout -k 5 30 srun -t 1 true
  log "up: node $host, $cpus CPUs, ${mem} MB, accounting $([ "$ACCOUNTING" = 1 ] && echo on || echo off); PIDs in $WORK/pids"
}

case "$cmd" in
up) up ;;
down) down ;;
*)
  echo "usage: slurm_cluster.sh up|down WORK" >&2
  exit 2
  ;;
esac
