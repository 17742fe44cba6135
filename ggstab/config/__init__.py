"""Config files: TOML in, validated SI domain objects out (the input edge)."""

from ggstab.config.load import MAX_CONFIG_BYTES, case_from_dict, load_case

__all__ = ["MAX_CONFIG_BYTES", "case_from_dict", "load_case"]
