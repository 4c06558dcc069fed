#!/usr/bin/env bash
# Render one frame split into parts with GNU parallel, then stitch it; or render the
# frames of an animation. Locally (-j), or over ssh hosts (--sshlogin, parallel's own).
#
#   contrib/parallel/render.sh [OPTIONS] -- SCENE [rta render FLAGS…]
#
# Tiles (default): job K runs `rta render … --tile K/N -o DIR/part_K.exr`, then
# `rta stitch DIR/part_*.exr -o OUT`. GNU parallel stops at the first failed job
# (--halt now,fail=1) and logs every job in DIR/joblog; run again with --resume-failed
# and only the jobs that failed or never ran are run again (each resumes from its
# --checkpoint), the others are kept. Parts stitch to the one-process render, bit for bit.
#
# Frames (--frames A..B): job F runs `rta render … --frame F -o OUT`, OUT's %04d being the
# frame number (e.g. -o frames/out_%04d.png).
#
# OPTIONS
#   -n N              parts (tiles mode; default 4)
#   -j J              jobs at a time (default: one per core); give rta --threads too
#   -o OUT            the stitched image, or the frames' pattern (default rta.png)
#   -d DIR            parts, joblog (default: OUT's name + .parts)
#   --frames A..B     frames mode: frames A to B-1
#   --resume-failed   rerun only what failed or did not run (parallel --resume-failed)
#   --rta PATH        the rta binary (default: rta on PATH)
#   --screen S --palette P --dither D --encoding E    passed to `rta stitch`
#   --parallel "ARGS" more GNU parallel arguments (e.g. "--sshlogin host1,host2")
set -euo pipefail

die() { echo "render.sh: $*" >&2; exit 2; }
n=4 jobs=() out=rta.png dir="" frames="" resume=() rta=rta stitch=() extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    -n) n=$2; shift 2 ;;
    -j) jobs=(-j "$2"); shift 2 ;;
    -o) out=$2; shift 2 ;;
    -d) dir=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --resume-failed) resume=(--resume-failed); shift ;;
    --rta) rta=$2; shift 2 ;;
    --screen|--palette|--dither|--encoding) stitch+=("$1" "$2"); shift 2 ;;
    --parallel) read -r -a extra <<<"$2"; shift 2 ;;
    --) shift; break ;;
    *) die "unknown option $1 (see the comment at the top of this script)" ;;
  esac
done
[ $# -ge 1 ] || die "expected -- SCENE [rta render flags…]"
command -v parallel >/dev/null || die "GNU parallel not found (Debian: parallel)"
rta=$(command -v "$rta") || die "rta binary not found (give --rta PATH)"
dir=${dir:-$(sed 's/_*%[0-9]*d//' <<<"${out%.*}").parts}
mkdir -p "$dir" "$(dirname "$out")"
run=(parallel -q --halt now,fail=1 --joblog "$dir/joblog" "${resume[@]}" "${jobs[@]}" "${extra[@]}")

if [ -n "$frames" ]; then
  a=${frames%%..*} b=${frames##*..}
  [[ "$a" =~ ^[0-9]+$ && "$b" =~ ^[0-9]+$ && $a -lt $b ]] || die "--frames: expected A..B with A < B"
  "${run[@]}" "$rta" render "$@" --frame '{}' --display none -o "$out" \
    --checkpoint "$dir/frame_{}.ckpt" --resume ::: $(seq "$a" $((b - 1)))
  exit 0
fi
[[ "$n" =~ ^[0-9]+$ && $n -ge 1 ]] || die "-n: expected a number of parts ≥ 1"
"${run[@]}" "$rta" render "$@" --tile "{}/$n" --display none -o "$dir/part_{}.exr" \
  --checkpoint "$dir/part_{}.ckpt" --resume ::: $(seq 0 $((n - 1)))
parts=()
for k in $(seq 0 $((n - 1))); do parts+=("$dir/part_$k.exr"); done
"$rta" stitch "${parts[@]}" "${stitch[@]}" -o "$out"
