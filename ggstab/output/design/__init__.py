"""Outputs of ggstab design: the JSON record, the report and the candidates' CSV."""
