"""Tidy CSV outputs of ggstab map (the figures are in ggstab.output.figures)."""
