#!/usr/bin/env bash
# Hostile and broken inputs, each recreated here and checked: exit code, a one-line
# message, no file outside the scene's directory opened (strace, where installed; a
# canary file whose contents must never appear otherwise), no hang (each run under
# `timeout 10`), and for the limit cases a peak RSS under 200 MB (`/usr/bin/time`).
#
#   tests/hostile/run.sh [NEW_RTA [OLD_RTA]]
#
# NEW_RTA defaults to target/release/rta. With OLD_RTA (a binary built from an earlier
# commit) each case also runs on it, side by side, for the "before" column. Prints a
# table case | before | after | verdict and exits non-zero if any "after" check fails.
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
new=$(realpath "${1:-$root/target/release/rta}")
old=${2:+$(realpath "$2")}
work=$(mktemp -d /tmp/rta-hostile.XXXXXX)
trap 'rm -rf "$work"' EXIT
scene="$work/scene"
out="$work/outside"
mkdir -p "$scene" "$out"
have_strace=0
command -v strace >/dev/null && have_strace=1
time_bin=/usr/bin/time
[ -x "$time_bin" ] || time_bin=""

# The canary: a valid triangle, a valid MTL, a buffer, all outside the scene's directory.
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n# CANARY-7f3a\n' >"$out/canary.obj"
printf 'newmtl CANARY-7f3a\nKd 1 0 0\n' >"$out/canary.mtl"
printf 'CANARY-7f3a.....................................' >"$out/canary.bin"
tri='v 0 0 0\nv 1 0 0\nv 0 1 0\n'
camera='[camera]\neye = [0, -5, 1]\ndirection = [0, 1, 0]\nfocal = 1.2\n'

# glTF with one triangle whose buffer is URI (the triangle's 3 floats × 3 vertices).
gltf() {
    printf '{"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],"bufferViews":[{"buffer":0,"byteLength":36}],"buffers":[{"byteLength":%s,"uri":"%s"}]}' "$2" "$1"
}

pass=0
fail=0
rows=()

# run BIN ARGS… → sets rc, msg (first stderr line), ms, rss_mb, opened_outside
prep=""
run() {
    local bin=$1
    shift
    # Files a case needs afresh before each binary (the old one may delete them).
    [ -n "$prep" ] && $prep
    local err="$work/stderr" tr="$work/trace" tm="$work/time"
    rm -f "$tr" "$tm"
    local pre=()
    [ -n "$time_bin" ] && pre=("$time_bin" -f %M -o "$tm")
    [ $have_strace = 1 ] && pre=("${pre[@]}" strace -f -qq -e trace=open,openat -o "$tr")
    local t0=$(date +%s%N)
    (cd "$scene" && timeout 10 "${pre[@]}" "$bin" "$@" >/dev/null 2>"$err" </dev/null)
    rc=$?
    ms=$((($(date +%s%N) - t0) / 1000000))
    [ $rc = 124 ] && rc=hang
    msg=$(head -c 400 "$err" | head -n 1)
    # clap adds a blank line and "For more information, try '--help'." to its one line.
    lines=$(grep -cv -e '^$' -e '^For more information' "$err")
    rss_mb=$([ -s "$tm" ] && echo $(($(tail -n 1 "$tm") / 1024)) || echo "?")
    opened_outside=0
    if [ $have_strace = 1 ] && [ -f "$tr" ]; then
        grep -v ENOENT "$tr" | grep -q "\"$out/" && opened_outside=1
    fi
    grep -q CANARY-7f3a "$err" && opened_outside=1
}

# case NAME WANT_RC WANT_MSG_REGEX RSS_LIMIT_MB(or -) ARGS…
case_() {
    local name=$1 want_rc=$2 want=$3 rss_limit=$4
    shift 4
    local before="not run"
    if [ -n "$old" ]; then
        run "$old" "$@"
        before="exit $rc, ${ms} ms, ${rss_mb} MB: ${msg:0:70}"
    fi
    run "$new" "$@"
    local ok=1 why=""
    [ "$rc" = "$want_rc" ] || { ok=0; why="exit $rc, want $want_rc"; }
    if [ "$want" != "-" ]; then
        echo "$msg" | grep -Eq -- "$want" || { ok=0; why="$why; message"; }
    fi
    [ "$lines" -le 2 ] || { ok=0; why="$why; $lines lines"; }
    # A case named *allow-path* lets rta read outside on purpose.
    if [ $opened_outside = 1 ] && [[ $name != *allow-path* ]]; then
        ok=0
        why="$why; opened a file outside"
    fi
    if [ "$rss_limit" != "-" ] && [ "$rss_mb" != "?" ] && [ "$rss_mb" -ge "$rss_limit" ]; then
        ok=0
        why="$why; RSS $rss_mb MB"
    fi
    local after="exit $rc, ${ms} ms, ${rss_mb} MB: ${msg:0:90}"
    if [ $ok = 1 ]; then
        pass=$((pass + 1))
        rows+=("$name|$before|$after|ok")
    else
        fail=$((fail + 1))
        rows+=("$name|$before|$after|FAIL ($why)")
    fi
}

toml_mesh() { printf "$camera[[object]]\nmesh = \"%s\"\n" "$1" >"$scene/$2"; }

# --- MTL ------------------------------------------------------------------------
printf "mtllib short.mtl\n$tri""usemtl a\nf 1 2 3\n" >"$scene/short.obj"
printf 'newmtl a\nKd 0.5 0.2\n' >"$scene/short.mtl"
case_ mtl-short-colour 2 'short.mtl:2:11: expected a third colour' 200 check short.obj
printf "mtllib grey.mtl\n$tri""usemtl a\nf 1 2 3\n" >"$scene/grey.obj"
printf 'newmtl a\nKd 0.5\n' >"$scene/grey.mtl"
case_ mtl-one-number-is-grey 0 '^$' 200 check grey.obj
printf "mtllib missing.mtl\n$tri""f 1 2 3\n" >"$scene/nomtl.obj"
case_ mtl-missing-warns 0 'warning: nomtl.obj:1:1: the MTL library "missing.mtl" is missing' 200 check nomtl.obj

# --- Confinement ----------------------------------------------------------------
toml_mesh "../outside/canary.obj" dotdot.toml
case_ toml-mesh-dotdot 2 'outside the scene.s directory.*--allow-path' 200 check dotdot.toml
toml_mesh "$out/canary.obj" abs.toml
case_ toml-mesh-absolute 2 'outside the scene.s directory' 200 check abs.toml
case_ toml-mesh-allow-path 0 '^$' 200 check abs.toml --allow-path "$out"
ln -sf "$out/canary.obj" "$scene/link.obj"
toml_mesh "link.obj" link.toml
case_ toml-mesh-symlink-out 2 'outside the scene.s directory' 200 check link.toml
printf "$camera[sky]\nkind = \"image\"\nfile = \"../outside/canary.bin\"\n" >"$scene/sky.toml"
case_ toml-sky-dotdot 2 'sky image .* outside' 200 check sky.toml
printf "mtllib ../outside/canary.mtl\n$tri""usemtl CANARY-7f3a\nf 1 2 3\n" >"$scene/mtlout.obj"
case_ obj-mtllib-dotdot 2 'MTL library .* outside' 200 check mtlout.obj
printf "mtllib /etc/passwd\n$tri""f 1 2 3\n" >"$scene/passwd.obj"
case_ obj-mtllib-etc-passwd 2 'outside' 200 check passwd.obj
gltf "../outside/canary.bin" 36 >"$scene/dotdot.gltf"
case_ gltf-uri-dotdot 2 'buffers\[0\]\.uri: the buffer file .* outside' 200 check dotdot.gltf
gltf "%2E%2E%2Foutside%2Fcanary.bin" 36 >"$scene/pct.gltf"
case_ gltf-uri-percent-dotdot 2 'buffers\[0\]\.uri: .* outside' 200 check pct.gltf
gltf "%2Fetc%2Fpasswd" 36 >"$scene/pctabs.gltf"
case_ gltf-uri-percent-etc-passwd 2 'outside' 200 check pctabs.gltf
printf "include = [\"../outside/canary.toml\"]\n$camera" >"$scene/inc.toml"
printf '[material.x]\ncolour = [1, 0, 0]\n' >"$out/canary.toml"
case_ toml-include-dotdot 2 'included file .* outside' 200 check inc.toml

# --- Devices, pipes, directories ----------------------------------------------------
mkfifo "$scene/fifo.obj"
toml_mesh "fifo.obj" fifo.toml
case_ fifo-as-mesh 2 'expected a regular file, found a FIFO' 200 check fifo.toml
printf "mtllib fifo.mtl\n$tri""f 1 2 3\n" >"$scene/fifomtl.obj"
mkfifo "$scene/fifo.mtl"
case_ fifo-as-mtl 2 'found a FIFO' 200 check fifomtl.obj
mkfifo "$scene/fifo.bin"
gltf "fifo.bin" 36 >"$scene/fifo.gltf"
case_ fifo-as-buffer 2 'found a FIFO' 200 check fifo.gltf
printf "mtllib /dev/zero\n$tri""f 1 2 3\n" >"$scene/zero.obj"
case_ mtllib-dev-zero 2 'outside' 200 check zero.obj
case_ mtllib-dev-zero-allowed 2 'expected a regular file, found a device' 200 check zero.obj --allow-path /dev
mkdir -p "$scene/dir.obj"
toml_mesh "dir.obj" dir.toml
case_ directory-as-mesh 2 'found a directory' 200 check dir.toml

# --- Limits over the whole scene ------------------------------------------------------
cp "$root/tests/data/bunny.obj" "$root/tests/data/bunny.mtl" "$scene/"
{
    printf "$camera"
    for i in $(seq 300); do printf '[[object]]\nmesh = "bunny.obj"\ntranslate = [%s, 0, 0]\n' "$i"; done
} >"$scene/bunnies.toml"
case_ max-objects-over-all-files 2 'over the limit of 10000 objects and triangles' 200 check bunnies.toml --max-objects 10000
truncate -s 600M "$scene/big.bin"
gltf "big.bin" 629145600 >"$scene/bigbuf.gltf"
case_ max-scene-bytes-external-buffer 2 'over the limit of .* bytes \(raise it with --max-scene-bytes\)' 200 check bigbuf.gltf
python3 - "$scene/sky.png" <<'EOF'
import struct, sys, zlib
w = h = 6000
raw = zlib.compress(b"".join(b"\0" + b"\x80" * (3 * w) for _ in range(h)), 9)
chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
open(sys.argv[1], "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) + chunk(b"IDAT", raw) + chunk(b"IEND", b""))
EOF
printf "$camera[sky]\nkind = \"image\"\nfile = \"sky.png\"\n" >"$scene/bigsky.toml"
case_ png-sky-decoded-size 2 'decoded sky image .* over the limit' 200 check bigsky.toml
case_ png-sky-max-image-pixels 2 'over the limit of 1000000 \(raise it with --max-image-pixels\)' 200 check bigsky.toml --max-image-pixels 1000000
{
    printf "$tri"
    python3 -c "import sys; sys.stdout.write('f' + ' 1' * 50000000 + '\\n')"
} >"$scene/longface.obj"
case_ obj-100MB-face-line 2 'longface.obj:4:1: this face brings the scene over the limit of 100000' 50 check longface.obj --max-objects 100000
{
    printf "$camera# "
    head -c 100000000 /dev/zero | tr '\0' 'x'
    printf '\n'
} >"$scene/longline.toml"
case_ toml-100MB-line 2 'expected a line of at most 1048576 bytes' 50 check longline.toml
case_ max-pixels-before-scene 2 'over the limit of 100 pixels' 200 render nothere.toml -o o.png --width 20 --height 20 --max-pixels 100
case_ extension-before-scene 2 'unknown image format' 200 render nothere.toml -o o.jpg
case_ model-before-scene 2 'unknown illumination model' 200 render nothere.toml -o o.png --model nosuch

# --- Checkpoints ----------------------------------------------------------------------
# The old binary deletes the scene or the image in some of these: written before each.
sphere() { printf "$camera[[object]]\nkind = \"sphere\"\ncentre = [0, 0, 1]\nradius = 1\n[[light]]\nposition = [0, -5, 5]\nintensity = [1, 1, 1]\n" >"$scene/s.toml"; }
ckpt_files() {
    sphere
    printf 'junk' >"$scene/old.ckpt"
}
ckpt_case() {
    prep=ckpt_files
    case_ "$@"
    prep=""
}
ckpt_case checkpoint-is-output 2 'it is the output image' 200 render s.toml -o s.png --width 8 --height 8 --checkpoint s.png
ckpt_case checkpoint-is-scene 2 'it is the scene file' 200 render s.toml -o s.png --width 8 --height 8 --checkpoint s.toml
toml_mesh "bunny.obj" b.toml
case_ checkpoint-is-a-mesh 2 'which the scene reads' 200 render b.toml -o b.png --width 8 --height 8 --checkpoint bunny.obj --resume
ckpt_case checkpoint-exists-without-resume 2 'add --resume or remove' 200 render s.toml -o s.png --width 8 --height 8 --checkpoint old.ckpt
ckpt_case checkpoint-damaged 2 'damaged checkpoint' 200 render s.toml -o s.png --width 8 --height 8 --checkpoint old.ckpt --resume
ckpt_case checkpoint-every-0 2 'checkpoint-every' 200 render s.toml -o s.png --width 8 --height 8 --checkpoint c.ckpt --checkpoint-every 0

# --- Messages -------------------------------------------------------------------------
# TOML's own escapes: the key holds a real ESC (set title) and a screen clear.
printf "$camera"'"\\u001b]0;pwned\\u0007\\u001b[2J" = 1\n' >"$scene/esc.toml"
case_ toml-terminal-escapes 2 'unknown key "\\u\{1b\}\]0;pwned' 200 check esc.toml
printf "$camera[[object]]\nkind = \"%s\"\n" "$(head -c 100000 /dev/zero | tr '\0' 'k')" >"$scene/longtok.toml"
case_ toml-long-token-cut 2 '"k{40}"…' 200 check longtok.toml
printf "$tri""f 1 2 -9223372036854775808\n" >"$scene/min.obj"
case_ obj-index-i64-min 2 'min.obj:4:7: expected a face vertex' 200 check min.obj
# A GLB whose JSON chunk claims 64 bytes of the 27 there are.
printf 'glTF\002\000\000\000\057\000\000\000\100\000\000\000JSON{"asset":{"version":"2.0"}}' >"$scene/cut.glb"
case_ glb-names-the-chunk 2 'JSON chunk' 200 check cut.glb
printf "$tri""f 1 2 3\n" >"$scene/t.obj"
python3 - "$scene/idx.gltf" <<'EOF'
import base64, struct, sys
pos = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
idx = b"ro\0\0" + struct.pack("<2I", 1, 2)
buf = base64.b64encode(pos + idx).decode()
open(sys.argv[1], "w").write('{"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},{"bufferView":1,"componentType":5125,"count":3,"type":"SCALAR"}],"bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":12}],"buffers":[{"byteLength":48,"uri":"data:application/octet-stream;base64,' + buf + '"}]}')
EOF
case_ gltf-index-bytes-not-echoed 2 'indices\[0\]: not a valid vertex index' 200 check idx.gltf

printf '\n%-34s | %-80s | %-100s | %s\n' case before after verdict
printf '%s\n' "$(printf '%.0s-' $(seq 240))"
for r in "${rows[@]}"; do
    IFS='|' read -r a b c d <<<"$r"
    printf '%-34s | %-80s | %-100s | %s\n' "$a" "$b" "$c" "$d"
done
echo
echo "$pass passed, $fail failed (strace: $([ $have_strace = 1 ] && echo yes || echo 'not installed: canary only'))"
[ $fail = 0 ]
