"""Outputs of ggstab check: records, their formats and the terminal report."""
