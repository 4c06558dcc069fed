#!/usr/bin/env bash
# Slurm for real, on this one machine (called by .ci/run; run as root, no systemd):
# installs slurm-wlm and munge if missing, writes a single-node slurm.conf, starts
# munged, slurmctld and slurmd directly, waits for the node to be idle, then
#   1. renders a small scene with render-array.sh in 4 array tasks (sbatch --wait) and
#      cmp's the stitched PNG against a one-process render;
#   2. reruns array index 2 alone and checks that its part and the image are unchanged;
#   3. renders frames of scenes/orbit.toml in an array (frames mode) and cmp's each
#      against `rta render --frame F`;
# and shuts the daemons down. A daemon that does not start fails the run with its log.
#
#   contrib/slurm/ci-check.sh [PATH/TO/rta]      (default target/release/rta)
set -euo pipefail
cd "$(dirname "$0")/../.."
rta=$(realpath "${1:-target/release/rta}")
[ -x "$rta" ] || { echo "ci-check.sh: $rta not built" >&2; exit 1; }
start=$SECONDS

if ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi

host=$(hostname)
cpus=$(nproc)
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /run/munge /var/log
cat >/etc/slurm/slurm.conf <<CONF
ClusterName=rta
SlurmctldHost=$host
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldLogFile=/var/log/slurmctld.log
SlurmdLogFile=/var/log/slurmd.log
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmUser=root
NodeName=$host CPUs=$cpus RealMemory=1000 State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=10 State=UP
CONF
echo "CgroupPlugin=cgroup/v1" >/etc/slurm/cgroup.conf

fail() {
  echo "ci-check.sh: $1" >&2
  for log in $2; do
    echo "---- $log" >&2
    tail -n 40 "$log" >&2 2>/dev/null || echo "(no log)" >&2
  done
  exit 1
}

started_munge=0
cleanup() {
  local pids
  pids=$(cat /run/slurmctld.pid /run/slurmd.pid 2>/dev/null || true)
  scontrol shutdown >/dev/null 2>&1 || true
  # The daemons stop a moment after the request: wait, so that a next run starts clean.
  for pid in $pids; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
  done
  if [ "$started_munge" = 1 ] && [ -f /run/munge/munged.pid ]; then
    kill "$(cat /run/munge/munged.pid)" 2>/dev/null || true
  fi
}
trap cleanup EXIT

if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  chown munge:munge /run/munge
  [ -f /etc/munge/munge.key ] || { /usr/sbin/mungekey --create 2>/dev/null || true; }
  su -s /bin/sh munge -c /usr/sbin/munged || fail "munged did not start" /var/log/munge/munged.log
  started_munge=1
  munge -n | unmunge >/dev/null || fail "munge does not work" /var/log/munge/munged.log
fi
slurmctld || fail "slurmctld did not start" /var/log/slurmctld.log
slurmd || fail "slurmd did not start" /var/log/slurmd.log
for _ in $(seq 60); do
  state=$(sinfo -h -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || fail "the node is not idle (sinfo says \"$state\")" "/var/log/slurmctld.log /var/log/slurmd.log"
echo "ci-check.sh: Slurm up, node idle after $((SECONDS - start)) s"

work=$(mktemp -d /tmp/rta-slurm.XXXXXX)
chmod 755 "$work"
scene=$(realpath scenes/default.rta)
flags=(--width 96 --height 72 --spp 4 --model pathtrace)

# 1. Four array tasks and a stitch job against one process.
contrib/slurm/render-array.sh -n 4 -m 2 --rta "$rta" --wait -o "$work/split.png" \
  --screen pcrt --dither floyd-steinberg -- "$scene" "${flags[@]}"
"$rta" render "$scene" "${flags[@]}" --screen pcrt --dither floyd-steinberg --display none -o "$work/one.png"
cmp "$work/split.png" "$work/one.png"
echo "ci-check.sh: 4 array tasks stitched = one process (cmp: identical)"

# 2. Array index 2 alone, as after a lost task: the same part, the same image.
parts="$work/split.parts"
cp "$parts/part_2.exr" "$work/part_2.before.exr"
cp "$work/split.png" "$work/split.before.png"
rm "$parts/part_2.exr"
[ "$("$rta" stitch --check "$parts"/part_*.exr 2>/dev/null || true)" = "--tile 2/4" ]
contrib/slurm/render-array.sh -n 4 --missing --rta "$rta" --wait -o "$work/split.png" \
  --screen pcrt --dither floyd-steinberg -- "$scene" "${flags[@]}"
cmp "$parts/part_2.exr" "$work/part_2.before.exr"
cmp "$work/split.png" "$work/split.before.png"
echo "ci-check.sh: index 2 rerun alone: part and image unchanged (cmp: identical)"

# 3. Frames: the animation's frames 10..13 in three array tasks.
contrib/slurm/render-array.sh --frames 10..13 --rta "$rta" --wait -o "$work/orbit_%04d.png" \
  -- "$(realpath scenes/orbit.toml)" --width 64 --height 48
for f in 10 11 12; do
  "$rta" render scenes/orbit.toml --width 64 --height 48 --frame $f --display none -o "$work/alone.png"
  cmp "$work/orbit_00$f.png" "$work/alone.png"
done
echo "ci-check.sh: frames 10..13 from array tasks = rta render --frame F (cmp: identical)"
rm -rf "$work"
echo "ci-check.sh: done in $((SECONDS - start)) s"
