#!/usr/bin/env bash
# Temporary files and checkpoints under attack:
#
# 1. Symlinks planted at every name the old naming could use (`.out.png.tmp<PID>` for
#    every PID up to 65536), at the output and at the checkpoint path, all pointing at
#    a "precious" file (or a file not yet made): the precious file must never be
#    written or created.
# 2. Concurrent renders to one output from separate PID namespaces (`unshare --pid
#    --fork`: each rta is PID 1, the case where PID-named temporary files collide):
#    ROUNDS rounds of 4 renders, every exit 0 and the final file complete (equal to a
#    render made alone).
#
#   tests/hostile/tempfiles.sh [RTA [ROUNDS]]      (needs root for unshare --pid)
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
rta=$(realpath "${1:-$root/target/release/rta}")
rounds=${2:-50}
work=$(mktemp -d /tmp/rta-tempfiles.XXXXXX)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
fail=0
args=(render --width 64 --height 48 --threads 1)

printf 'precious' >precious
python3 - <<'EOF'
import os
for pid in range(1, 65537):
    os.symlink("precious", f".out.png.tmp{pid}")
EOF
"$rta" "${args[@]}" -o out.png
echo "render beside 65536 planted temp-name symlinks: exit $?"
unshare --pid --fork "$rta" "${args[@]}" -o out.png
echo "the same as PID 1 (unshare --pid --fork): exit $?"
ln -s precious link.png
"$rta" "${args[@]}" -o link.png
echo "output path a symlink: exit $?, link.png is now $(stat -c %F link.png)"
ln -s precious link.ckpt
"$rta" "${args[@]}" -o c.png --checkpoint link.ckpt
echo "checkpoint path a symlink: exit $? (refused: the file exists)"
"$rta" "${args[@]}" -o c.png --checkpoint link.ckpt --resume 2>&1 | head -1
ln -s not-yet-made dangling.ckpt
"$rta" "${args[@]}" -o d.png --checkpoint dangling.ckpt --resume
echo "checkpoint a dangling symlink, --resume: exit $?; not-yet-made exists: $([ -e not-yet-made ] && echo yes || echo no)"
if [ "$(cat precious)" = precious ] && [ ! -e not-yet-made ]; then
    echo "symlink attack: the precious file was never written: ok"
else
    echo "symlink attack: FAIL: precious is now $(head -c 8 precious | od -c | head -1)"
    fail=1
fi
find . -maxdepth 1 -name '.*.rta-tmp' | grep -q . && { echo "FAIL: temporary files left"; fail=1; }

rm -f .out.png.tmp*
"$rta" "${args[@]}" --spp 4 -o alone.png
failures=0
for r in $(seq "$rounds"); do
    pids=()
    for k in 1 2 3 4; do
        unshare --pid --fork "$rta" "${args[@]}" --spp 4 -o shared.png 2>>errors.txt &
        pids+=($!)
    done
    for p in "${pids[@]}"; do
        wait "$p" || failures=$((failures + 1))
    done
    cmp -s alone.png shared.png || { failures=$((failures + 1)); echo "round $r: shared.png differs"; }
done
echo "concurrent renders in PID namespaces: $rounds rounds × 4, $failures failures"
[ -s errors.txt ] && head -3 errors.txt
left=$(find . -maxdepth 1 -name '.*.rta-tmp' | wc -l)
echo "temporary files left: $left"
[ "$failures" = 0 ] && [ "$left" = 0 ] || fail=1
exit $fail
