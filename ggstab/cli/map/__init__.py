"""``ggstab map``: the command (:mod:`.command`) and one module per chart it draws."""

from ggstab.cli.map.command import map_command

__all__ = ["map_command"]
