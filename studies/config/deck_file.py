"""The FE deck of ``carbody.model: deck``: read once, its extent along x is the body length.

As for an imported mesh (studies.config.mesh_file), the deck's body lies along x;
:func:`deck_body_length` sets ``carbody.length`` to its extent when the configuration is read.
What the deck holds that carbody does not model is refused by fem.inp_reader with its line, or
listed in one warning per reading.
"""

import functools
import logging
from pathlib import Path

from ..errors import ConfigError
from .mesh_file import body_length_from_extent, warn_parts
from .schema import config_path

__all__ = ["configured_deck", "deck_body_length"]

log = logging.getLogger(__name__)
_SUFFIXES = {".inp": "inp", ".bdf": "bdf", ".dat": "bdf", ".nas": "bdf"}


@functools.lru_cache(maxsize=4)
def _read_deck(path, kind, units, _stamp):
    """The deck of a file (cached on path, format, units, mtime and size)."""
    from fem.bdf_reader import read_bdf
    from fem.deck import DeckError
    from fem.inp_reader import read_inp
    from fem.shell_mesh import check_mesh_quality

    try:
        deck = (read_inp if kind == "inp" else read_bdf)(path, units=units)
        check_mesh_quality(deck.mesh, Path(path).name)
    except (DeckError, ValueError) as e:
        raise ConfigError(f"carbody.deck.file: {e}") from e
    warn_parts(deck.mesh, Path(path).name)
    if deck.ignored:
        kinds = {}
        star = "*" if kind == "inp" else ""
        for line, keyword in deck.ignored:
            kinds.setdefault(keyword, []).append(line)
        listed = "; ".join(f"{star}{k} (line{'s' if len(v) > 1 else ''} "
                           f"{', '.join(map(str, v[:5]))}{', ...' if len(v) > 5 else ''})"
                           for k, v in kinds.items())
        log.warning("%s: not read (carbody models no such thing in a free-free body): %s",
                    Path(path).name, listed)
    return deck


def configured_deck(config):
    """The deck of ``carbody.deck.file`` as read, and its path.

    Returns
    -------
    deck : fem.inp_reader.Deck
    path : pathlib.Path

    Raises
    ------
    ConfigError
        No file, a format carbody does not read, or a deck it cannot read (naming the line).
    """
    dc = config.carbody.deck
    if not dc.file:
        raise ConfigError("carbody.deck.file: required for carbody.model: deck, got ''")
    path = Path(config_path(config, dc.file))
    kind = dc.format or _SUFFIXES.get(path.suffix.lower())
    if kind is None:
        raise ConfigError(f"carbody.deck.format: not given, and the suffix of {path.name} is "
                          f"none of {', '.join(_SUFFIXES)}; give format: inp or bdf")
    try:
        stat = path.stat()
        stamp = (stat.st_mtime_ns, stat.st_size)
    except OSError:
        stamp = None  # read_inp reports the missing file
    return _read_deck(str(path), kind, dc.units, stamp), path


def deck_body_length(config, length_given):
    """The configuration of a deck body with ``carbody.length`` set to the deck's x extent.

    ``length_given``: whether the file sets ``carbody.length``; if so it must equal the extent
    to studies.config.mesh_file.LENGTH_TOLERANCE (relative).
    """
    deck, path = configured_deck(config)
    return body_length_from_extent(config, length_given, deck.mesh, f"the deck {path.name}",
                                   "deck")
