#!/usr/bin/env bash
# A single-node Slurm on localhost for the cluster test (tests/pipeline_slurm.rs):
#   .ci/slurm.sh install   Debian's slurm-wlm and munge (apt-get)
#   .ci/slurm.sh start DIR write DIR/slurm.conf, start munged, slurmctld and slurmd, wait
#                          until the node is idle; their process ids go to DIR/pids
#   .ci/slurm.sh stop DIR  stop the daemons by those process ids
# Run as root (the daemons run as root, SlurmUser=root). The node has the machine's cores.
set -euo pipefail
cmd=${1:?install, start DIR or stop DIR}
case "$cmd" in
install)
    if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq
        apt-get install -y -qq slurm-wlm munge >/dev/null
    fi
    ;;
start)
    dir=$(realpath -m "${2:?state folder}")
    mkdir -p "$dir"/state "$dir"/spool "$dir"/munge "$dir"/log
    host=$(hostname -s)
    cores=$(nproc)
    mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))
    cat >"$dir/slurm.conf" <<CONF
ClusterName=grainflow-ci
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cores RealMemory=$mem State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
    key=$dir/munge/munge.key
    dd if=/dev/urandom bs=1 count=1024 of="$key" 2>/dev/null
    chmod 400 "$key"
    munged --force --key-file="$key" --socket="$dir/munge/socket" \
        --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" \
        --seed-file="$dir/munge/seed"
    # Slurm finds munge's socket through its own option.
    echo "AuthInfo=socket=$dir/munge/socket" >>"$dir/slurm.conf"
    slurmctld -f "$dir/slurm.conf"
    slurmd -f "$dir/slurm.conf"
    for _ in $(seq 1 60); do
        if SLURM_CONF="$dir/slurm.conf" sinfo -h -o %T 2>/dev/null | grep -q idle; then
            break
        fi
        sleep 1
    done
    SLURM_CONF="$dir/slurm.conf" sinfo -h -o %T | grep -q idle || {
        echo "slurm did not come up; logs in $dir/log" >&2
        exit 1
    }
    {
        cat "$dir/munge/munged.pid"
        cat "$dir/slurmctld.pid"
        cat "$dir/slurmd.pid"
    } >"$dir/pids"
    ;;
stop)
    dir=$(realpath -m "${2:?state folder}")
    if [ -f "$dir/pids" ]; then
        while read -r pid; do kill "$pid" 2>/dev/null || true; done <"$dir/pids"
        rm -f "$dir/pids"
    fi
    ;;
*)
    echo "unknown command $cmd: allowed install, start DIR, stop DIR" >&2
    exit 2
    ;;
esac
