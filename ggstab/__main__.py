"""``python -m ggstab``."""

from ggstab.cli import main

main()
