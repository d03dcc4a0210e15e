"""The papers' reproductions in one place: Wang et al. 2022 and Khadanga and Lee.

:mod:`studies.wang2022` (its devices, weights and tables), :mod:`studies.khadanga` (its LQG
and Table III) and :mod:`studies.reproduction` (what both share), with Wang et al. 2022's device
LQR of :mod:`coupling.device_lqr`, re-exported for the studies that use the papers' designs.
What reproduces and what does not is in docs/papers.md.
"""

from coupling.device_lqr import (
    LQR_OUTPUTS,
    DeviceDesign,
    lqr_device_design,
    lqr_device_gain,
    lqr_device_plant,
)

from .khadanga import (
    KHADANGA,
    KHADANGA_FORCE_WEIGHT,
    KHADANGA_Q0,
    KHADANGA_SENSOR_NOISE,
    KHADANGA_TABLE3_SPEED,
    khadanga,
    khadanga_lqg,
    khadanga_plant,
    lqg_outputs,
)
from .reproduction import (
    coupled_frequencies_hz,
    format_reproduction,
    modal_controllability,
    realisability,
)
from .wang2022 import CORRECT_FORM_INPUT_WEIGHT, PT_DEVICE, SPEEDS, WANG2022, wang2022

__all__ = [
    "CORRECT_FORM_INPUT_WEIGHT", "KHADANGA", "KHADANGA_FORCE_WEIGHT", "KHADANGA_Q0",
    "KHADANGA_SENSOR_NOISE", "KHADANGA_TABLE3_SPEED", "LQR_OUTPUTS", "PT_DEVICE", "SPEEDS",
    "WANG2022", "DeviceDesign", "coupled_frequencies_hz", "format_reproduction", "khadanga",
    "khadanga_lqg", "khadanga_plant", "lqg_outputs", "lqr_device_design", "lqr_device_gain",
    "lqr_device_plant", "modal_controllability", "realisability", "wang2022",
]
