#!/usr/bin/env bash
# Draws the boom sizing page's picture into docs/images/ with the command a user would
# type, and writes the optimum's config beside it for the page (docs/design.md shows
# it): the shipped design spec configs/designs/3u-boom.toml. Run from the repo root.
set -euo pipefail
ggstab design configs/designs/3u-boom.toml --plot docs/images/3u-boom-design.png \
    --write-config /tmp/3u-boom-optimum.toml -q > /dev/null
cat /tmp/3u-boom-optimum.toml
