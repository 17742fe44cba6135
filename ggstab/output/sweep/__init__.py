"""Outputs of ggstab sweep: the JSON record and the summaries."""
