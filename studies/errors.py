"""The two errors of the studies layer, reported by the command line in one line, exit 2.

:class:`ConfigError`: an invalid configuration value, raised while a config is read or used;
:class:`UserError`: any other problem with the user's input (a file that cannot be written, a
mode number out of range). Both sit at the bottom of the studies imports.
"""

__all__ = ["ConfigError", "UserError"]


class ConfigError(Exception):
    """Invalid configuration; the message is one line, ``<key path>: <problem>, got <value>``."""


class UserError(Exception):
    """An error caused by the user's input: reported in one line, exit status 2."""
