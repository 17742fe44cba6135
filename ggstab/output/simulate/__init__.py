"""Outputs of ggstab simulate: records, the report and the trajectory rows."""
