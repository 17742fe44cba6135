"""``ggstab map``: one module per chart (k-plane, wheel, eccentric), the command in :mod:`.command`."""

from ggstab.cli.map.command import map_command

__all__ = ["map_command"]
