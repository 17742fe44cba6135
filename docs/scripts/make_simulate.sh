#!/usr/bin/env bash
# Draws the simulate page's pictures into docs/images/ with the commands a user would type
# (the damped pair needs its own script: it builds the bodies in Python). Run from the
# repo root.
set -euo pipefail
# The roll-yaw oscillatory body tumbles, so simulate exits 1: the picture is written all the same.
status=0
ggstab simulate configs/psiaki.toml configs/debra-delp.toml configs/roll-yaw-oscillatory.toml \
    --plot docs/images/simulate.png -q > /dev/null || status=$?
[ "$status" -le 1 ] || exit "$status"
python docs/scripts/make_simulate_damped.py
