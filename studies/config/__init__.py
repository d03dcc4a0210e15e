"""The YAML configuration of a study, read into frozen dataclasses (SI units).

One module per section: ``carbody`` (length, model, beam, ``analysis``), ``shell`` (the
parametric shell body and the imported mesh), ``reduction``, ``vehicle`` (vehicle, track,
response band), ``sweep`` and ``tuning``; ``schema`` holds the building blocks of the
validation, ``mesh_file`` reads an imported mesh once, and ``study`` the whole ``Config``, its
loading and the built-in bodies (``defaults/*.yaml``). Every key is in docs/config.md.
"""

from ..errors import ConfigError
from .study import (
    BUILTIN_BODIES,
    DEFAULT_CONFIG_PATH,
    DEFAULTS_DIR,
    Config,
    builtin_config,
    config_to_dict,
    default_config,
    load_config,
    parse_config,
    source_label,
)

__all__ = [
    "BUILTIN_BODIES", "DEFAULTS_DIR", "DEFAULT_CONFIG_PATH", "Config", "ConfigError",
    "builtin_config", "config_to_dict", "default_config", "load_config", "parse_config",
    "source_label",
]
