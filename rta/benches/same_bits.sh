#!/usr/bin/env bash
# Renders every scene of scenes/ under every registered model at 1 and 4 samples per pixel
# with two rta binaries, and compares the EXR bytes: a refactoring that should not change
# pixels (moving code, new registries) must leave every image bit-identical.
#
#   rta/benches/same_bits.sh OLD_RTA NEW_RTA [WIDTH HEIGHT]
#
# Build OLD_RTA from the commit before the change (a `git worktree` of it, `cargo build
# --release -p rta`). Prints one line per scene and model, then "N identical, M differ";
# exits 1 when any image differs.
set -euo pipefail
old=$1 new=$2 w=${3:-96} h=${4:-72}
cd "$(dirname "$0")/../.."
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
models=$("$new" models | awk 'NF && $1 !~ /^parameters/ && $2 ~ /^§/ {print $1}')
same=0 differ=0
for scene in scenes/*.rta scenes/*.toml; do
  for model in $models; do
    for spp in 1 4; do
      args=(render "$scene" --model "$model" --spp "$spp" --width "$w" --height "$h" --threads 2)
      "$old" "${args[@]}" -o "$out/old.exr" 2>/dev/null
      "$new" "${args[@]}" -o "$out/new.exr" 2>/dev/null
      if cmp -s "$out/old.exr" "$out/new.exr"; then
        same=$((same + 1))
      else
        differ=$((differ + 1))
        echo "DIFFER: $scene --model $model --spp $spp"
      fi
    done
  done
  echo "$scene: done"
done
echo "$same identical, $differ differ"
[ "$differ" -eq 0 ]
