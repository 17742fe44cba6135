"""Output edge, grouped by what it serves.

:mod:`~ggstab.output.check`, :mod:`~ggstab.output.sweep`, :mod:`~ggstab.output.simulate`
and :mod:`~ggstab.output.map` hold each command's records, formats and reports;
:mod:`~ggstab.output.ci` the CI integrations (GitHub, JUnit, the margin and baseline
gates); :mod:`~ggstab.output.figures` the plots; :mod:`~ggstab.output.io` what they all
share (atomic and committed writes, row tables, text made safe for each format). Input
readers (baselines, overlays) are on the input side, in :mod:`ggstab.config`.
"""
