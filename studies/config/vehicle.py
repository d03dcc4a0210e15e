"""YAML configuration of the vehicle, the track and the response band (SI units).

Keys ``vehicle``, ``track`` and ``response`` of a config file, next to ``carbody`` and
``analysis`` (:mod:`studies.config`). Every key is optional; the defaults are the vehicle of
Khadanga and Lee, Table II, on an FRA class 6 track. docs/config.md lists them all.
"""

from __future__ import annotations

from dataclasses import dataclass

from coupling.track import SPECTRUM_NAMES

from .schema import Field, between, nonnegative, one_of, positive, rule

__all__ = [
    "VehicleCarbodyConfig",
    "BogiesConfig",
    "DeviceConfig",
    "VehicleConfig",
    "TrackConfig",
    "ResponseConfig",
    "VEHICLE_SPECS",
    "MODE_SOURCES",
    "CONVENTIONS",
]

MODE_SOURCES = ("closed_form", "rigid", "fe")
CONVENTIONS = ("physical", "paper")


@dataclass(frozen=True)
class VehicleCarbodyConfig:
    """The carbody as the vehicle model sees it: rigid inertia and vertical modes.

    ``mass`` and ``pitch_inertia`` left None come from the carbody model (``carbody:``).
    ``modes: closed_form`` uses the free-free Euler-Bernoulli modes of ``carbody.beam``
    (uniform EI_vertical, mass per length, length); ``frequencies_hz`` overrides their
    frequencies (Wang et al. 2022 prescribes 12.3 and 17 Hz). ``modes: fe`` couples the FE carbody
    reduced as ``carbody.reduction`` says (its mass, pitch inertia and modes; ``n_modes``,
    ``frequencies_hz`` and ``damping_ratio`` here then do not apply, except that the damping
    ratio is the default of ``carbody.reduction.damping.ratio``).
    """

    mass: float | None = None                      # kg
    pitch_inertia: float | None = 2345778.0        # kg m^2 (Khadanga and Lee, Table II)
    modes: str = "closed_form"                     # closed_form | rigid | fe
    n_modes: int = 1                               # elastic modes kept
    frequencies_hz: tuple[float, ...] | None = None
    damping_ratio: float = 0.00907                 # Khadanga and Lee: mu I beta^4 / (2 rho omega)


@dataclass(frozen=True)
class BogiesConfig:
    """Two or more identical bogies; primary values per wheelset, secondary per bogie.

    The bogie centres sit at ``x`` (m from the front) or, when ``x`` is not given, at
    ``L/2 -/+ semi_spacing``.
    """

    x: tuple[float, ...] | None = None              # m from the front
    semi_spacing: float = 8.75                     # m, L_b: half the bogie-centre distance
    mass: float = 7000.0                           # kg
    pitch_inertia: float = 7865.0                  # kg m^2
    half_wheelbase: float = 1.25                   # m
    primary_stiffness: float = 2.37e6              # N/m per wheelset
    primary_damping: float = 78400.0               # N s/m per wheelset
    secondary_stiffness: float = 355900.0          # N/m per bogie
    secondary_damping: float = 113000.0            # N s/m per bogie

    def positions(self, length):
        """Bogie-centre positions (m from the front) on a body of ``length`` m."""
        if self.x is not None:
            return tuple(self.x)
        return (0.5 * length - self.semi_spacing, 0.5 * length + self.semi_spacing)


@dataclass(frozen=True)
class DeviceConfig:
    """An underframe suspended device: spring, damper and inerter in parallel."""

    x: float                                       # m from the front
    mass: float                                    # kg
    stiffness: float                               # N/m
    damping: float                                 # N s/m
    inertance: float = 0.0                         # kg; 0 = traditional device (PT)
    name: str = ""
    # semi-active limits (SAT, SAIB): total damping and inertance the device can be set to
    damping_range: tuple[float, float] = (0.0, 2.0e5)    # N s/m
    inertance_range: tuple[float, float] = (0.0, 1.0e4)  # kg (Wang et al. 2022: up to 1e4 kg)


@dataclass(frozen=True)
class VehicleConfig:
    """Carbody (as seen by the vehicle), bogies and underframe devices."""

    carbody: VehicleCarbodyConfig = VehicleCarbodyConfig()
    bogies: BogiesConfig = BogiesConfig()
    devices: tuple[DeviceConfig, ...] = ()


@dataclass(frozen=True)
class TrackConfig:
    """Track irregularity spectrum and running speeds."""

    spectrum: str = "fra_6"                        # german_low, german_high, fra_1 .. fra_6
    speeds_kmh: tuple[float, ...] = (200.0, 250.0, 300.0, 350.0)


@dataclass(frozen=True)
class ResponseConfig:
    """Frequency band and grid of the response spectra, and the spectral convention."""

    band_hz: tuple[float, ...] = (0.3, 100.0)      # Hz, Wang et al. 2022's band
    lines: int = 2500                              # frequency lines, Wang et al. 2022's N
    convention: str = "physical"                   # physical | paper (Wang et al. 2022 as printed)
    track_seed: int = 0                            # of the random track of the semi-active runs


def _band(value):
    if len(value) != 2 or not 0.0 < value[0] < value[1]:
        return "must be [low, high] with 0 < low < high"
    return None


def _range(value):
    if len(value) != 2 or not 0.0 <= value[0] <= value[1]:
        return "must be [low, high] with 0 <= low <= high"
    return None


all_positive = rule(lambda v: all(x > 0 for x in v), "must all be > 0")

VEHICLE_SPECS = {
    VehicleCarbodyConfig: (
        Field("mass", "float", positive, optional=True),
        Field("pitch_inertia", "float", positive, optional=True),
        Field("modes", "str", one_of(MODE_SOURCES)),
        Field("n_modes", "int", between(0, 200)),
        Field("frequencies_hz", "floats", all_positive, optional=True),
        Field("damping_ratio", "float", nonnegative),
    ),
    BogiesConfig: (
        Field("x", "floats", optional=True),
        Field("semi_spacing", "float", positive),
        Field("mass", "float", positive),
        Field("pitch_inertia", "float", positive),
        Field("half_wheelbase", "float", positive),
        Field("primary_stiffness", "float", positive),
        Field("primary_damping", "float", nonnegative),
        Field("secondary_stiffness", "float", positive),
        Field("secondary_damping", "float", nonnegative),
    ),
    DeviceConfig: (
        Field("x", "float"),
        Field("mass", "float", positive),
        Field("stiffness", "float", positive),
        Field("damping", "float", nonnegative),
        Field("inertance", "float", nonnegative),
        Field("name", "str"),
        Field("damping_range", "floats", _range),
        Field("inertance_range", "floats", _range),
    ),
    VehicleConfig: (
        Field("carbody", VehicleCarbodyConfig),
        Field("bogies", BogiesConfig),
        Field("devices", ("list", DeviceConfig)),
    ),
    TrackConfig: (
        Field("spectrum", "str", one_of(SPECTRUM_NAMES)),
        Field("speeds_kmh", "floats", all_positive),
    ),
    ResponseConfig: (
        Field("band_hz", "floats", _band),
        Field("lines", "int", between(10, 1_000_000)),
        Field("convention", "str", one_of(CONVENTIONS)),
        Field("track_seed", "int", between(0, 2**31 - 1)),
    ),
}
