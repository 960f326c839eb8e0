#!/usr/bin/env bash
# `make test-slurm`: run the quick config through the SLURM executor on a one-node
# SLURM cluster built on this machine, and check its results equal a local run's.
#
#  1. installs (once) Debian's slurm-wlm, slurmdbd, munge and mariadb-server, and the
#     executor plugin into .venv at its locked version (requirements-slurm.lock);
#  2. in private network, mount and PID namespaces (`unshare`): brings up loopback,
#     starts munged, MariaDB, slurmdbd, slurmctld and slurmd on 127.0.0.1 with the
#     configuration in workflow/slurm/*.conf.in, registers cluster, account and user
#     with sacctmgr, waits for the node to be idle and for `srun hostname`;
#  3. runs `snakemake --profile profiles/slurm --configfile config/quick.yaml
#     --directory build/slurm $TARGETS` (default `all`: the whole quick config), then
#     the same targets locally into build/slurm-local; checks that both started from
#     nothing and ran every planned job, and that sacct shows every submitted job
#     COMPLETED; compares every netCDF file (python -m nlsph.publish.review --exact);
#  4. stops every daemon it started (trap on EXIT; the PID namespace then takes down
#     anything left), so nothing keeps running and nothing under /etc changes.
#
# Where things are: configs, daemon logs and the run's logs in SLURM_TEST_DIR (kept
# after the run); sockets and state (munge's socket, key and seed, pid files, slurmctld's
# state and slurmd's spool, MariaDB's data) on a tmpfs mounted at SLURM_TEST_STATE in
# the private mount namespace (gone when the run ends). munged refuses a socket whose
# directory's path is not searchable by every user ("Socket is inaccessible: execute
# permissions for all required"): a checkout under /root (0700) is such a path, so the
# sockets cannot live in the checkout. Before installing anything, the script checks
# that every directory above SLURM_TEST_STATE is searchable by all and not writable by
# others (unless sticky, as /tmp), and says what to set if not.
# `bash workflow/slurm/test_slurm.sh --check-paths` does only that check.
#
# Needs root (daemons, apt). Environment knobs:
#   SLURM_TEST_TARGETS  snakemake targets      (default: all, the whole quick config)
#   SLURM_TEST_DIR      configs and logs       (default: build/slurm-cluster)
#   SLURM_TEST_STATE    sockets and state      (default: /run/nlsph-test-slurm, or
#                                               /tmp/nlsph-test-slurm without /run)
#   SLURM_TEST_RTOL     comparison tolerance   (default: 0, exact)
#   SLURM_TEST_ARGS     extra snakemake arguments for the SLURM run, e.g.
#                       "--slurm-status-command squeue" to try the fallback
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
HERE=$REPO/workflow/slurm
VENV=$REPO/.venv
RUN=${SLURM_TEST_DIR:-$REPO/build/slurm-cluster}
if [[ -d /run && -w /run ]]; then STATE_DEFAULT=/run/nlsph-test-slurm; else STATE_DEFAULT=/tmp/nlsph-test-slurm; fi
STATE=${SLURM_TEST_STATE:-$STATE_DEFAULT}
TARGETS=${SLURM_TEST_TARGETS:-all}
RTOL=${SLURM_TEST_RTOL:-0}
EXTRA_ARGS=${SLURM_TEST_ARGS:-}
CONFIG=config/quick.yaml
PARTITION=main          # must match default-resources.slurm_partition in profiles/slurm
CPUS=$(nproc)
MEM_MB=20000
PKGS=(slurm-wlm slurmdbd munge mariadb-server)

say() { printf '\n== test-slurm %s: %s\n' "$(date -u +%H:%M:%S)" "$*"; }
die() { printf '\ntest-slurm FAILED: %s\n' "$*" >&2; exit 1; }

# The directories above STATE as munged checks them: each searchable by all (o+x) and
# not writable by group or others unless sticky. Prints the first that is not, and why.
state_path_problem() {
    local dir=$1 mode
    [[ $dir == /* ]] || { echo "$dir: not an absolute path"; return 0; }
    dir=$(dirname "$dir")
    while :; do
        if [[ -e $dir ]]; then
            mode=$(stat -L -c %a "$dir")
            if ((!(8#$mode & 1))); then
                echo "$dir (mode $mode) is not searchable by all users: munged refuses a socket below it"
                return 0
            fi
            if ((8#$mode & 8#022)) && ((!(8#$mode & 8#1000))); then
                echo "$dir (mode $mode) is writable by others without the sticky bit: munged calls that insecure"
                return 0
            fi
        fi
        [[ $dir == / ]] && return 1
        dir=$(dirname "$dir")
    done
}
check_state_path() {
    local why
    if why=$(state_path_problem "$STATE"); then
        die "sockets and state cannot go to $STATE: $why. Set SLURM_TEST_STATE to a path below directories every user can search, e.g. SLURM_TEST_STATE=/tmp/nlsph-test-slurm (nothing was installed)"
    fi
}
if [[ "${1:-}" == --check-paths ]]; then
    check_state_path
    echo "test-slurm paths: sockets and state on a private tmpfs at $STATE; configs and logs in $RUN"
    exit 0
fi

# ---------------------------------------------------------------- 1. install (host)
if [[ "${1:-}" != --inside ]]; then
    [[ $(id -u) == 0 ]] || die "needs root (installs packages and starts daemons)"
    [[ -x $VENV/bin/python ]] || die "no $VENV; run 'make env' first"
    check_state_path                          # before anything is installed
    missing=()
    for p in "${PKGS[@]}"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
    done
    if ((${#missing[@]})); then
        say "installing ${missing[*]} from Debian"
        # Keep the packages' init scripts from starting system-wide daemons
        # (mariadb on :3306, munge, slurm*): this script starts its own, privately.
        own_policy=0
        if [[ ! -e /usr/sbin/policy-rc.d ]]; then
            printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d && chmod +x /usr/sbin/policy-rc.d
            own_policy=1
        fi
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" \
            || { ((own_policy)) && rm -f /usr/sbin/policy-rc.d; die "apt-get install ${missing[*]}"; }
        ((own_policy)) && rm -f /usr/sbin/policy-rc.d
    fi
    want=$(sed -n 's/.*"snakemake-executor-plugin-slurm==\([^"]*\)".*/\1/p' "$REPO/pyproject.toml")
    have=$("$VENV/bin/python" -c 'import importlib.metadata as m; print(m.version("snakemake-executor-plugin-slurm"))' 2>/dev/null || true)
    if [[ -z $want || $have != "$want" ]]; then
        say "installing the executor plugin (requirements-slurm.lock)"
        "$VENV/bin/python" -m pip install --quiet --require-hashes --no-deps -r "$REPO/requirements-slurm.lock"
    fi
    command -v unshare >/dev/null || die "unshare (util-linux) not found"
    mkdir -p "$REPO/build"
    exec 9>"$REPO/build/.test-slurm.lock"    # inherited by the namespaced half
    flock -n 9 || die "another 'make test-slurm' is running in $REPO"
    # Everything below runs in its own network namespace (only lo: the daemons are
    # reachable on 127.0.0.1 only and cannot collide with other services' ports),
    # mount namespace (our slurm.conf appears at /etc/slurm for this run only) and
    # PID namespace (when the script ends, the kernel kills whatever it left).
    exec unshare --net --mount --pid --fork --mount-proc --kill-child \
        /usr/bin/env bash "${BASH_SOURCE[0]}" --inside
fi

# ------------------------------------------------------- 2. daemons (in namespaces)
cd "$REPO"
export PATH=$VENV/bin:$PATH
unset SLURM_CONF            # the default /etc/slurm/slurm.conf is ours (bind mount)
T0=$(date +%s)

STARTED=()                   # "name:pidfile", stopped in reverse order
stop_all() {
    local rc=$?
    set +e
    trap - EXIT INT TERM
    say "stopping daemons"
    command -v scancel >/dev/null && scancel --full --user=root >/dev/null 2>&1
    for ((i = ${#STARTED[@]} - 1; i >= 0; i--)); do
        local name=${STARTED[i]%%:*} pidfile=${STARTED[i]#*:} pid
        pid=$(cat "$pidfile" 2>/dev/null) || continue
        kill -TERM "$pid" 2>/dev/null || continue
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
        kill -0 "$pid" 2>/dev/null && { echo "   $name ($pid) ignored TERM; killing"; kill -KILL "$pid"; }
        echo "   stopped $name (pid $pid)"
    done
    umount /etc/slurm 2>/dev/null
    umount "$STATE" 2>/dev/null && rmdir "$STATE" 2>/dev/null   # sockets, state, ~180 MB of accounting tables
    if ((rc)); then
        echo "   daemon logs: $RUN/log/"
        printf '\ntest-slurm FAILED (exit %s) after %ss\n' "$rc" $(($(date +%s) - T0)) >&2
    fi
    exit "$rc"
}
trap stop_all EXIT
trap 'exit 130' INT TERM

wait_for() {  # wait_for SECONDS DESCRIPTION COMMAND...
    local secs=$1 what=$2 end=$((SECONDS + $1)); shift 2
    while ((SECONDS < end)); do
        timeout 10 "$@" >/dev/null 2>&1 && return 0
        sleep 0.5
    done
    die "timed out after ${secs}s waiting for $what (logs: $RUN/log)"
}

ip link set lo up
# Slurm resolves its listening address with getaddrinfo(AF_INET, AI_ADDRCONFIG), which
# fails when the only IPv4 address is 127.0.0.1. One private address on lo satisfies it;
# it exists only inside this namespace, so nothing outside can reach the daemons.
ip addr add 10.254.0.1/32 dev lo
rm -rf "$RUN" && mkdir -p "$RUN"/{etc,log}
# sockets and state: a tmpfs private to this mount namespace, at a path munged accepts
mkdir -p -m 755 "$STATE"
mount -t tmpfs -o mode=0755,size=2g nlsph-test-slurm "$STATE" || die "cannot mount a tmpfs at $STATE"
mkdir -p "$STATE"/{munge,msock,mysql,spool/ctld,spool/d,run}
chmod 700 "$STATE/munge" && chmod 755 "$STATE/msock"
HOST=$(hostname -s)
DBD_PORT=6819 MYSQL_PORT=3306
DB_PASS=$(od -An -N12 -tx1 /dev/urandom | tr -d ' \n')
fill() {
    sed -e "s#@STATE@/munge/munge.socket#$STATE/msock/munge.socket#g; s#@STATE@#$STATE#g; s#@RUN@#$RUN#g" \
        -e "s#@HOST@#$HOST#g; s#@CPUS@#$CPUS#g; s#@MEM_MB@#$MEM_MB#g; s#@PARTITION@#$PARTITION#g" \
        -e "s#@CTLD_PORT@#6817#g; s#@SLURMD_PORT@#6818#g; s#@DBD_PORT@#$DBD_PORT#g" \
        -e "s#@MYSQL_PORT@#$MYSQL_PORT#g; s#@DB_PASS@#$DB_PASS#g" "$1"
}
fill "$HERE/slurm.conf.in" >"$RUN/etc/slurm.conf"
fill "$HERE/slurmdbd.conf.in" >"$RUN/etc/slurmdbd.conf"
chmod 600 "$RUN/etc/slurmdbd.conf"       # slurmdbd refuses a readable password file
mount --bind "$RUN/etc" /etc/slurm        # private to this mount namespace

say "munged"
mungekey --create --keyfile="$STATE/munge/munge.key"
munged --socket="$STATE/msock/munge.socket" --key-file="$STATE/munge/munge.key" \
    --pid-file="$STATE/run/munged.pid" --log-file="$RUN/log/munged.log" --seed-file="$STATE/munge/munged.seed"
STARTED+=("munged:$STATE/run/munged.pid")
munge -S "$STATE/msock/munge.socket" -n | unmunge -S "$STATE/msock/munge.socket" >/dev/null \
    || die "munge credential round trip failed"

say "MariaDB (private data directory $STATE/mysql, 127.0.0.1:$MYSQL_PORT)"
mariadb-install-db --no-defaults --user=root --datadir="$STATE/mysql" --skip-test-db \
    --auth-root-authentication-method=socket >"$RUN/log/mariadb-install.log" 2>&1 \
    || die "mariadb-install-db (see $RUN/log/mariadb-install.log)"
mariadbd --no-defaults --user=root --datadir="$STATE/mysql" --bind-address=127.0.0.1 \
    --port=$MYSQL_PORT --socket="$STATE/run/mysqld.sock" --pid-file="$STATE/run/mysqld.pid" \
    --log-error="$RUN/log/mariadb.log" --skip-name-resolve \
    --innodb-buffer-pool-size=128M --innodb-lock-wait-timeout=900 </dev/null >/dev/null 2>&1 &
STARTED+=("mariadbd:$STATE/run/mysqld.pid")
SQL=(mariadb --no-defaults --socket="$STATE/run/mysqld.sock" -u root)
wait_for 60 "MariaDB" "${SQL[@]}" -e 'SELECT 1'
"${SQL[@]}" -e "CREATE DATABASE slurm_acct_db;
    CREATE USER 'slurm'@'127.0.0.1' IDENTIFIED BY '$DB_PASS';
    GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1';"

say "slurmdbd"
slurmdbd
STARTED+=("slurmdbd:$STATE/run/slurmdbd.pid")
wait_for 60 "slurmdbd" sacctmgr -n list cluster
sacctmgr -i add cluster nlsph >/dev/null
sacctmgr -i add account nlsph Description="nlsph replication" Organization=nlsph >/dev/null
sacctmgr -i add user root Account=nlsph >/dev/null
sacctmgr -i modify user root set DefaultAccount=nlsph >/dev/null

say "slurmctld and slurmd (node $HOST: $CPUS CPUs, ${MEM_MB} MB, partition $PARTITION)"
slurmctld
STARTED+=("slurmctld:$STATE/run/slurmctld.pid")
wait_for 60 "slurmctld" scontrol ping
slurmd
STARTED+=("slurmd:$STATE/run/slurmd.pid")
wait_for 60 "node $HOST idle in sinfo" bash -c "[[ \$(sinfo -h -n $HOST -o %t) == idle ]]"
sinfo
[[ $(timeout 60 srun -N1 -n1 hostname) == "$HOST" ]] || die "srun hostname did not answer $HOST"
echo "srun hostname: $HOST"
sacctmgr -n list association format=cluster,account,user%8
T_UP=$(($(date +%s) - T0))
echo "cluster up after ${T_UP}s"

# ----------------------------------------------------------------- 3. SLURM vs local
# Both runs start from nothing: no results/, no stamps (nlsph.pipeline.freshness finds nothing
# fresh), no .snakemake/ metadata. So each must run every job of the plan below.
rm -rf build/slurm build/slurm-local

say "plan: dry run of $TARGETS in the empty build/slurm (resources as they will be submitted)"
# shellcheck disable=SC2086
snakemake -n --profile profiles/slurm --configfile "$CONFIG" --directory build/slurm \
    $TARGETS >"$RUN/log/plan.txt" 2>&1 || die "dry run failed (log: $RUN/log/plan.txt)"
rm -rf build/slurm                     # the dry run leaves .snakemake/ behind
n_plan=$(sed -n 's/^total[[:space:]]\+\([0-9]\+\)$/\1/p' "$RUN/log/plan.txt" | tail -1)
[[ -n $n_plan ]] || die "no job count in the dry run (log: $RUN/log/plan.txt)"
# A job asking for more than the node has is never scheduled (sbatch refuses it:
# "Requested node configuration is not available"): refuse before submitting.
max_mem=$(grep -o 'mem_mb=[0-9]*' "$RUN/log/plan.txt" | cut -d= -f2 | sort -n | tail -1)
max_thr=$(sed -n 's/^[[:space:]]*threads: \([0-9]\+\)$/\1/p' "$RUN/log/plan.txt" | sort -n | tail -1)
max_rt=$(grep -o 'runtime=[0-9]*' "$RUN/log/plan.txt" | cut -d= -f2 | sort -n | tail -1)
max_thr=${max_thr:-1}
echo "planned: $n_plan jobs; largest request: $max_thr thread(s), ${max_mem} MB, ${max_rt} min" \
     "(node: $CPUS CPUs, $MEM_MB MB, partition MaxTime=INFINITE)"
((max_mem <= MEM_MB && max_thr <= CPUS)) \
    || die "a job requests more than the node has (${max_thr} threads / ${max_mem} MB > $CPUS / $MEM_MB); SLURM would never run it"

# "N of M steps (100%) done": the last progress line of a snakemake log
steps_done() { sed -n 's/^\([0-9]\+\) of \([0-9]\+\) steps (100%) done$/\1 \2/p' "$1" | tail -1; }
n_stamps() { find "$1/results/stamps" -name '*.json' 2>/dev/null | wc -l; }

say "snakemake through SLURM: $TARGETS${EXTRA_ARGS:+ ($EXTRA_ARGS)}"
t=$(date +%s)
# shellcheck disable=SC2086
set +e
snakemake --profile profiles/slurm --configfile "$CONFIG" --directory build/slurm \
    $EXTRA_ARGS $TARGETS 2>&1 | tee "$RUN/log/snakemake-slurm.log" | grep -E --line-buffered \
    'SLURM run ID|steps \(|Error in|Exception|WorkflowError|Elapsed'
rc=${PIPESTATUS[0]}
set -e
T_SLURM=$(($(date +%s) - t))
((rc == 0)) || die "snakemake through SLURM exited $rc (log: $RUN/log/snakemake-slurm.log, job logs: build/slurm/.snakemake/slurm_logs)"
read -r s_done s_total <<<"$(steps_done "$RUN/log/snakemake-slurm.log")"
n_sub=$(grep -c 'submitted with SLURM jobid' "$RUN/log/snakemake-slurm.log" || true)
((s_done == n_plan && s_total == n_plan)) \
    || die "SLURM run: ${s_done:-?} of ${s_total:-?} steps done, the plan has $n_plan"
echo "SLURM run: $s_done of $n_plan steps, $n_sub submitted to SLURM" \
     "($((n_plan - n_sub)) target rule(s) without a command, run by snakemake itself);" \
     "$(n_stamps build/slurm) job stamps written"

say "accounting database (sacct): jobs of this run"
RUNID=$(sed -n 's/^SLURM run ID: //p' "$RUN/log/snakemake-slurm.log" | head -1)
SACCT=(sacct -X --clusters all --name "$RUNID" --starttime now-1days)
"${SACCT[@]}" --format=JobID,Comment%58,Account,Partition,AllocCPUS,ReqMem,Timelimit,State,ExitCode,Elapsed \
    >"$RUN/log/sacct.txt"
head -2 "$RUN/log/sacct.txt"
# (a few targets may have none of these rules: grep's "no match" must not end the run)
{ grep -E 'rule_(dirichlet_2d_level|dirichlet_particles_2d_level|work_precision|manifest|summary)' "$RUN/log/sacct.txt" || true; } \
    | sort -k10,10 -r | awk 'NR <= 8'    # not head: with pipefail, sort would die of SIGPIPE
echo "   ... (all $(($(wc -l <"$RUN/log/sacct.txt") - 2)) rows: $RUN/log/sacct.txt)"
"${SACCT[@]}" -n -P --format=State | sort | uniq -c | sed 's/^/   state: /'
read -r E_SUM E_MAX <<<"$("${SACCT[@]}" -n -P --format=ElapsedRaw | awk '{s += $1; if ($1 > m) m = $1} END {print s + 0, m + 0}')"
echo "   Elapsed: sum $E_SUM s, longest $E_MAX s"
# Memory is not enforced on this cluster (no cgroups; jobacct_gather/linux only samples,
# every 30 s and at the end of each step), so this is a report, not a check: a job's
# steps (the jobstep Snakemake in "batch", the rule under srun) against its --mem.
ids=$("${SACCT[@]}" -n -P --format=JobIDRaw | paste -sd,)
sacct --clusters all -j "$ids" -n -P --format=JobIDRaw,Comment,ReqMem,MaxRSS >"$RUN/log/sacct-steps.txt"
python - "$RUN/log/sacct-steps.txt" <<'PY' || echo "   (memory report failed; steps: $RUN/log/sacct-steps.txt)"
import re, sys
unit = {"K": 1 / 1024, "M": 1, "G": 1024, "T": 1024**2}
mb = lambda v: float(v[:-1]) * unit[v[-1]] if re.fullmatch(r"[\d.]+[KMGT]", v) else 0.0
req, used, rule = {}, {}, {}
for line in open(sys.argv[1]):
    jid, comment, reqmem, maxrss = (line.rstrip("\n").split("|") + [""] * 4)[:4]
    base = jid.split(".")[0]
    if "." not in jid:
        req[base], rule[base] = mb(reqmem), comment
    used[base] = used.get(base, 0.0) + mb(maxrss)
over = sorted((used[j] / req[j], j) for j in req if req[j] and used.get(j, 0) > req[j])
print(f"   memory (not enforced here): {len(over)} of {len(req)} jobs' steps together peaked above --mem", end="")
if over:
    r, j = over[-1]
    print(f"; most: {rule[j]} {used[j]:.0f} MB for --mem {req[j]:.0f} MB", end="")
print(f" (steps: {sys.argv[1]})")
PY
n_done=$("${SACCT[@]}" -n -P --format=State | grep -c '^COMPLETED$' || true)
n_all=$("${SACCT[@]}" -n -P --format=State | wc -l)
((n_all == n_sub && n_done == n_all)) \
    || die "sacct: $n_done of $n_all jobs COMPLETED, $n_sub submitted"

say "the same targets locally (snakemake -j$CPUS)"
t=$(date +%s)
# shellcheck disable=SC2086
snakemake -j"$CPUS" --configfile "$CONFIG" --directory build/slurm-local $TARGETS \
    >"$RUN/log/snakemake-local.log" 2>&1 || die "local snakemake failed (log: $RUN/log/snakemake-local.log)"
T_LOCAL=$(($(date +%s) - t))
read -r l_done l_total <<<"$(steps_done "$RUN/log/snakemake-local.log")"
((l_done == n_plan && l_total == n_plan)) \
    || die "local run: ${l_done:-?} of ${l_total:-?} steps done, the plan has $n_plan"
(($(n_stamps build/slurm-local) == $(n_stamps build/slurm))) \
    || die "job stamps: $(n_stamps build/slurm) (SLURM) != $(n_stamps build/slurm-local) (local)"
echo "local run: $l_done of $n_plan steps; $(n_stamps build/slurm-local) job stamps written"

say "comparing netCDF results (build/slurm vs build/slurm-local)"
set +e
python -m nlsph.publish.review build/slurm/results build/slurm-local/results --exact --rtol "$RTOL" --json "$RUN/log/compare.json"
rc_cmp=$?
set -e
# The record of this run (pass or fail), which docs/cluster.md quotes
# (make readme): commit, versions, job counts and states, times, the comparison.
RECORD=$REPO/docs/notes/slurm-last-run.json
python - "$RUN/log/compare.json" "$RECORD" <<PY
import json, subprocess, sys, time
from importlib.metadata import version
git = lambda *a: subprocess.run(["git", "-C", "$REPO", *a], capture_output=True, text=True).stdout.strip()
rec = {"date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "commit": git("rev-parse", "HEAD"),
       "dirty": bool(git("status", "--porcelain", "--untracked-files=no")),
       "slurm": (lambda r: (r.stdout or r.stderr).strip())(subprocess.run(["sinfo", "--version"], capture_output=True, text=True)),
       "plugin": version("snakemake-executor-plugin-slurm"), "snakemake": version("snakemake"),
       "targets": "$TARGETS", "config": "$CONFIG", "jobs_planned": $n_plan, "jobs_submitted": $n_sub,
       "jobs_completed": $n_done, "sacct_elapsed_sum_s": $E_SUM, "sacct_elapsed_max_s": $E_MAX,
       "cluster_startup_s": $T_UP, "slurm_run_s": $T_SLURM, "local_run_s": $T_LOCAL, "cpus": $CPUS,
       "comparison": json.load(open(sys.argv[1]))}
rec["passed"] = rec["comparison"]["equal"] and rec["jobs_completed"] == rec["jobs_submitted"]
open(sys.argv[2], "w").write(json.dumps(rec, indent=1) + "\n")
print(f"   record: {sys.argv[2]}")
PY
((rc_cmp == 0)) || die "the SLURM run and the local run disagree (table above; record: $RECORD)"

say "PASSED: $n_all SLURM jobs COMPLETED in sacct; results equal the local run's"
printf '   targets: %s (%s jobs each run)\n   cluster start-up %ss, SLURM run %ss, local run %ss, total %ss\n' \
    "$TARGETS" "$n_plan" "$T_UP" "$T_SLURM" "$T_LOCAL" $(($(date +%s) - T0))
