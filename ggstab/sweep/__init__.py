"""Parameter sweeps and Monte Carlo over a base spacecraft (``ggstab sweep``)."""
