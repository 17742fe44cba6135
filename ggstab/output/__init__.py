"""Output edge: machine-readable records, file formats and the terminal report."""
