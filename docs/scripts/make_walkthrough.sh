#!/usr/bin/env bash
# Draws the README's and the tutorial's walk-through pictures (the boom CubeSat) into
# docs/images/, with the same commands the walk-through shows. Run from the repo root.
set -euo pipefail
out=docs/images
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
ggstab map -o "$out/cubesat-boom-map.png" -s configs/cubesat-boom.toml --orientations -q
ggstab sweep configs/sweeps/boom-length.toml -o "$tmp/boom.csv" -q > /dev/null
ggstab map -o "$out/cubesat-boom-sweep.png" --overlay "$tmp/boom.csv" -s configs/cubesat-boom.toml -q
ggstab simulate configs/cubesat-boom.toml --plot "$out/cubesat-boom-simulate.png" -q > /dev/null
# The 3U boom after deployment: yaw-free while the dampers take out the spin and the
# cone (300 orbits, about 20 s).
ggstab simulate configs/cubesat-3u-boom.toml --angles-deg 30 20 -15 --rates-deg-s 0.03 -0.02 0.3 \
    --orbits 300 --plot "$out/cubesat-3u-deployment.png" -q > /dev/null
