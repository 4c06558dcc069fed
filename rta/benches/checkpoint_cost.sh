#!/usr/bin/env bash
# What `--checkpoint-every 1` costs: a 2048 × 2048 render of the default scene (SPP
# samples per pixel, default 4) with and without a checkpoint, alternated, RUNS each
# (default 5); prints every time, the medians, the spreads (max − min) and the ratio.
# Saves append only the new tiles, so the cost should stay a few per cent.
#
#   rta/benches/checkpoint_cost.sh [RTA [RUNS [SPP]]]
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
rta=$(realpath "${1:-$root/target/release/rta}")
runs=${2:-5}
spp=${3:-4}
work=$(mktemp -d /tmp/rta-ckpt-bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
args=(render --width 2048 --height 2048 --spp "$spp" -o "$work/out.exr")
secs() { local t0=$(date +%s%N); "$@" >/dev/null 2>&1; echo $((($(date +%s%N) - t0) / 1000000)); }
none=()
ckpt=()
for i in $(seq "$runs"); do
    none+=("$(secs "$rta" "${args[@]}")")
    rm -f "$work/c.ckpt"
    ckpt+=("$(secs "$rta" "${args[@]}" --checkpoint "$work/c.ckpt" --checkpoint-every 1)")
done
median() { printf '%s\n' "$@" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
spread() { printf '%s\n' "$@" | sort -n | awk 'NR==1{lo=$1} {hi=$1} END {print hi-lo}'; }
mn=$(median "${none[@]}")
mc=$(median "${ckpt[@]}")
echo "no checkpoint (ms):           ${none[*]}  median $mn  spread $(spread "${none[@]}")"
echo "--checkpoint-every 1 (ms):    ${ckpt[*]}  median $mc  spread $(spread "${ckpt[@]}")"
awk -v a="$mn" -v b="$mc" 'BEGIN {printf "cost: %+.1f %% (median over median)\n", 100 * (b - a) / a}'
