"""The papers' reproductions in one place: Wang et al. 2022 and Khadanga and Lee.

:mod:`studies.papers.wang2022` (its devices, weights and tables; its appendix model in
:mod:`studies.papers.wang2022_appendix`), :mod:`studies.papers.khadanga` (its LQG and Table
III) and :mod:`studies.papers.reproduction` (what both share). Wang et al. 2022's device LQR
itself is :mod:`coupling.device_lqr`. What reproduces and what does not is in docs/papers.md.
"""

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
    "KHADANGA_SENSOR_NOISE", "KHADANGA_TABLE3_SPEED", "PT_DEVICE", "SPEEDS",
    "WANG2022", "coupled_frequencies_hz", "format_reproduction", "khadanga",
    "khadanga_lqg", "khadanga_plant", "lqg_outputs",
    "modal_controllability", "realisability", "wang2022",
]
