#!/usr/bin/env bash
# A one-node SLURM cluster on this machine, on loopback, for testing the slurm profile.
#
#   tests/slurm/cluster.sh install       Debian's slurmctld slurmd slurm-client munge, services not started
#   tests/slurm/cluster.sh start DIR     munged, slurmctld, slurmd; state, logs and pid files under DIR
#   tests/slurm/cluster.sh stop DIR      stop those three daemons by their pid files, restore slurm.conf
#
# Needs root (the daemons run as root, the config must be /etc/slurm/slurm.conf because the
# plugin's job step drops SLURM_CONF). See ../../README.md, "Running on a cluster".
set -euo pipefail

CONF=/etc/slurm/slurm.conf
MARK="# rtgel test cluster"

install() {
    if command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null \
        && command -v sbatch >/dev/null; then
        return 0
    fi
    # The packages' maintainer scripts would start the services; policy-rc.d exiting 101 forbids it.
    local policy=/usr/sbin/policy-rc.d restore=""
    if [ -e "$policy" ]; then
        cp -p "$policy" "$policy.rtgel-saved"
        restore=1
    fi
    printf '#!/bin/sh\nexit 101\n' >"$policy"
    chmod +x "$policy"
    export DEBIAN_FRONTEND=noninteractive
    apt-get install -y --no-install-recommends slurmctld slurmd slurm-client munge >/dev/null ||
        { apt-get update >/dev/null && apt-get install -y --no-install-recommends slurmctld slurmd slurm-client munge >/dev/null; }
    if [ -n "$restore" ]; then mv "$policy.rtgel-saved" "$policy"; else rm -f "$policy"; fi
}

write_conf() {
    local dir=$1 host cpus mem
    host=$(hostname -s)
    cpus=$(nproc)
    mem=${RTGEL_SLURM_MEM_MB:-2000}
    if [ -e "$CONF" ] && ! head -1 "$CONF" | grep -q "^$MARK"; then
        cp -p "$CONF" "$dir/slurm.conf.saved"
    fi
    mkdir -p /etc/slurm
    # MinJobAge: completed jobs stay visible to scontrol for an hour (the test checks them after the run).
    cat >"$CONF" <<EOF
$MARK (written by tests/slurm/cluster.sh; state under $dir)
ClusterName=rtgel
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
ReturnToService=2
MinJobAge=3600
SlurmctldPort=6817
SlurmdPort=6818
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
}

start() {
    local dir=$1
    mkdir -p "$dir/state" "$dir/spool"
    write_conf "$dir"
    mkdir -p /run/munge /var/log/munge /var/lib/munge
    chown munge:munge /run/munge /var/log/munge /var/lib/munge
    [ -s /etc/munge/munge.key ] || { mungekey -c -f && chown munge:munge /etc/munge/munge.key; }
    # munged runs as munge, which may not reach DIR: its pid file lives in /run/munge, and a copy
    # in DIR marks it as ours. A munged already running here is used and left alone.
    if ! pgrep -x munged >/dev/null; then
        runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/munged.rtgel.pid
        cp /run/munge/munged.rtgel.pid "$dir/munged.pid"
    fi
    /usr/sbin/slurmctld
    /usr/sbin/slurmd
    # Ready when the node is idle (slurmd registered with slurmctld).
    local i
    for i in $(seq 60); do
        if sinfo -h -o %T 2>/dev/null | grep -qx idle; then
            return 0
        fi
        sleep 0.5
    done
    echo "cluster.sh: the node did not come up within 30 s; see $dir/slurmctld.log and $dir/slurmd.log" >&2
    sinfo >&2 || true
    return 1
}

stop() {
    local dir=$1 name pid i
    for name in slurmd slurmctld munged; do
        [ -s "$dir/$name.pid" ] || continue
        pid=$(cat "$dir/$name.pid")
        kill "$pid" 2>/dev/null || continue
        for i in $(seq 50); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.1
        done
        kill -0 "$pid" 2>/dev/null && kill -9 "$pid" 2>/dev/null || true
        rm -f "$dir/$name.pid"
    done
    if [ -e "$dir/slurm.conf.saved" ]; then
        mv "$dir/slurm.conf.saved" "$CONF"
    elif [ -e "$CONF" ] && head -1 "$CONF" | grep -q "^$MARK"; then
        rm -f "$CONF"
    fi
}

case "${1:-}" in
install) install ;;
start) start "${2:?usage: cluster.sh start DIR}" ;;
stop) stop "${2:?usage: cluster.sh stop DIR}" ;;
*)
    echo "usage: $0 install | start DIR | stop DIR" >&2
    exit 2
    ;;
esac
