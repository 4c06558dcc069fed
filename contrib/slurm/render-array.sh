#!/usr/bin/env bash
# Render one frame split over a Slurm job array, then stitch it in a job that waits for
# the array (--dependency=afterok); or render an animation, one frame per array task.
#
#   contrib/slurm/render-array.sh [OPTIONS] -- SCENE [rta render FLAGS…]
#
# Tiles (default): task K of the array renders `--tile K/N` into DIR/part_K.exr, then
# `rta stitch DIR/part_*.exr -o OUT` runs once every task has succeeded. A task that is
# preempted or killed by SIGTERM saves its finished tiles (--checkpoint DIR/part_K.ckpt)
# and Slurm requeues it (--requeue); the requeued task resumes from there (--resume), so
# its part is the bits it would have been. The split is cost-balanced and the same in
# every task: the parts stitch to the one-process render, byte for byte.
#
# Frames (--frames A..B): task I renders `--frame A+I` into OUT, whose `%04d` becomes the
# frame number (e.g. -o frames/out_%04d.png); a frame rendered in a task is the very
# file `rta render SCENE --frame F` writes.
#
# OPTIONS
#   -n N              parts (tiles mode; default 4)
#   -m M              at most M array tasks at a time (default: no limit)
#   -o OUT            the stitched image, or the frames' pattern (default rta.png)
#   -d DIR            parts, task scripts and Slurm logs (default: OUT's name + .parts;
#                     no % in it: Slurm reads % in log names)
#   --frames A..B     frames mode: frames A to B-1, one per task
#   --only LIST       submit only these array indices (e.g. 2 or 1,3): rerun parts
#   --missing         submit only the parts `rta stitch --check` reports missing
#   --rta PATH        the rta binary (default: rta on PATH)
#   --wait            return when the work is done (sbatch --wait), with its status
#   --screen S --palette P --dither D --encoding E    passed to `rta stitch`
#   --sbatch "ARGS"   more sbatch arguments (partition, account, time…)
set -euo pipefail

die() { echo "render-array.sh: $*" >&2; exit 2; }
n=4 m="" out=rta.png dir="" frames="" only="" missing=0 rta=rta wait=() stitch=() extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    -n) n=$2; shift 2 ;;
    -m) m=$2; shift 2 ;;
    -o) out=$2; shift 2 ;;
    -d) dir=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --missing) missing=1; shift ;;
    --rta) rta=$2; shift 2 ;;
    --wait) wait=(--wait); shift ;;
    --screen|--palette|--dither|--encoding) stitch+=("$1" "$2"); shift 2 ;;
    --sbatch) read -r -a extra <<<"$2"; shift 2 ;;
    --) shift; break ;;
    *) die "unknown option $1 (see the comment at the top of this script)" ;;
  esac
done
[ $# -ge 1 ] || die "expected -- SCENE [rta render flags…]"
command -v sbatch >/dev/null || die "sbatch not found: this script needs Slurm (Debian: slurm-wlm)"
rta=$(command -v "$rta") || die "rta binary not found (give --rta PATH)"
out=$(realpath -m "$out")
# The default DIR drops a frame pattern from OUT's name: Slurm reads % in --output.
dir=$(realpath -m "${dir:-$(sed 's/_*%[0-9]*d//' <<<"${out%.*}").parts}")
mkdir -p "$dir" "$(dirname "$out")"
# The scene and flags, quoted once for the task script.
render_args=$(printf ' %q' "$@")

if [ -n "$frames" ]; then
  a=${frames%%..*} b=${frames##*..}
  [[ "$a" =~ ^[0-9]+$ && "$b" =~ ^[0-9]+$ && $a -lt $b ]] || die "--frames: expected A..B with A < B"
  count=$((b - a))
  cat >"$dir/task.sh" <<TASK
#!/usr/bin/env bash
# One frame of the animation: array index I renders frame $a + I.
set -euo pipefail
f=\$(( $a + SLURM_ARRAY_TASK_ID ))
exec $(printf %q "$rta") render$render_args --frame "\$f" --display none -o $(printf %q "$out") \\
  --checkpoint $(printf %q "$dir")/frame_\$f.ckpt --resume
TASK
else
  [[ "$n" =~ ^[0-9]+$ && $n -ge 1 ]] || die "-n: expected a number of parts ≥ 1"
  count=$n
  cat >"$dir/task.sh" <<TASK
#!/usr/bin/env bash
# One part of the frame: array index K renders --tile K/N. N is the array's task count,
# or RTA_PARTS when only some indices were submitted (a rerun).
set -euo pipefail
k=\$SLURM_ARRAY_TASK_ID
n=\${RTA_PARTS:-\$SLURM_ARRAY_TASK_COUNT}
exec $(printf %q "$rta") render$render_args --tile "\$k/\$n" --display none \\
  -o $(printf %q "$dir")/part_\$k.exr --checkpoint $(printf %q "$dir")/part_\$k.ckpt --resume
TASK
fi
chmod +x "$dir/task.sh"

indices="0-$((count - 1))"
if [ "$missing" = 1 ]; then
  [ -z "$frames" ] || die "--missing is for tiles; rerun frames with --only"
  shopt -s nullglob
  parts=("$dir"/part_*.exr)
  if [ ${#parts[@]} -gt 0 ]; then
    list=$("$rta" stitch --check "${parts[@]}" 2>/dev/null | sed -n 's|^--tile \([0-9]*\)/.*|\1|p' | paste -sd, -) || true
    [ -n "$list" ] || { echo "render-array.sh: no part is missing"; only=""; indices=""; }
    indices=${list:-}
  fi
fi
[ -z "$only" ] || indices=$only
limit=${m:+%$m}

jobid=""
if [ -n "$indices" ]; then
  # A partial array (--only, --missing) is told the real number of parts.
  parts_env=ALL
  [ "$indices" = "0-$((count - 1))" ] || parts_env=ALL,RTA_PARTS=$count
  array_wait=()
  [ -z "$frames" ] || array_wait=("${wait[@]}")
  jobid=$(sbatch --parsable --requeue --job-name=rta-parts --array="$indices$limit" \
    --export="$parts_env" --output="$dir/slurm-%A_%a.out" "${array_wait[@]}" "${extra[@]}" \
    "$dir/task.sh")
  jobid=${jobid%%;*}
  echo "render-array.sh: array job $jobid (indices $indices)"
fi
[ -z "$frames" ] || exit 0

dep=()
[ -z "$jobid" ] || dep=(--dependency="afterok:$jobid" --kill-on-invalid-dep=yes)
stitch_cmd="$(printf %q "$rta") stitch $(printf %q "$dir")/part_*.exr"
for s in "${stitch[@]}"; do stitch_cmd+=" $(printf %q "$s")"; done
stitch_cmd+=" -o $(printf %q "$out")"
sid=$(sbatch --parsable --job-name=rta-stitch "${dep[@]}" --output="$dir/slurm-stitch-%j.out" \
  "${wait[@]}" "${extra[@]}" --wrap "$stitch_cmd")
echo "render-array.sh: stitch job ${sid%%;*} → $out"
