"""The physics core: pure numpy functions that broadcast over arrays.

Nothing here imports a CLI, terminal, plotting or validation library (enforced by
an import-linter contract in ``pyproject.toml``).
"""
