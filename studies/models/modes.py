"""The modal-analysis study: free-free modes of the configured carbody, as a table and JSON."""

import dataclasses
import time
from dataclasses import dataclass

import numpy as np

from fem.eigen import Modes, free_free_modes, modal_mass_at_unit_displacement
from fem.labels import DOF_GROUPS, energy_shares, labels_from_shares

from ..config import source_label
from .carbody import build_model

__all__ = ["ModalAnalysis", "modal_analysis", "modes_summary", "format_modes_table"]

SCHEMA = "carbody.modes/1"


@dataclass(frozen=True)
class ModalAnalysis:
    """Result of :func:`modal_analysis`.

    Attributes
    ----------
    config : studies.config.Config
    model : fem.carbody.BeamModel
    modes : fem.eigen.Modes
        Labelled elastic modes and the rigid-body modes.
    energy_shares : dict of str -> (n_modes,) float
        Share of each kind of motion in each mode, the basis of the labels.
    seconds : dict
        Wall time of ``"assembly"`` and ``"eigen"``, s.
    """

    config: object
    model: object
    modes: Modes
    energy_shares: dict
    seconds: dict

    @property
    def rigid_body_residual(self):
        """``|K R| / (|K| |R|)`` of the rigid-body modes (numerically zero)."""
        return self.modes.rigid_body_residual


def _energy_shares(model, modes):
    """Beam: strain energy per DOF group; shell: kinetic energy of a section-wise fit."""
    if hasattr(model, "theory"):
        return dict(zip(DOF_GROUPS, energy_shares(model.K, modes.shapes).T, strict=True))
    from fem.shell_labels import SHELL_KINDS, shell_energy_shares

    table = shell_energy_shares(model.nodes, modes.shapes, model.M.diagonal()[0::6],
                                getattr(model.mesh, "end_wall_nodes", None))
    return dict(zip(SHELL_KINDS, table.T, strict=True))


def _element_count(model):
    mesh = model.mesh
    if hasattr(model, "theory"):
        return len(mesh.elements)
    return len(mesh.quads) + len(mesh.triangles)


def modal_analysis(config):
    """Assemble the carbody of ``config`` and compute its free-free modes.

    Parameters
    ----------
    config : studies.config.Config

    Returns
    -------
    ModalAnalysis
    """
    start = time.perf_counter()
    model = build_model(config)
    assembled = time.perf_counter()
    R = model.rigid_body_modes()
    modes = free_free_modes(model.K, model.M, R, n_modes=config.analysis.n_modes)
    shares = _energy_shares(model, modes)
    labels = labels_from_shares(np.column_stack(list(shares.values())), shares)
    modes = dataclasses.replace(modes, labels=labels)
    solved = time.perf_counter()
    return ModalAnalysis(
        config=config,
        model=model,
        modes=modes,
        energy_shares=shares,
        seconds={"assembly": assembled - start, "eigen": solved - assembled},
    )


def modes_summary(result):
    """JSON-ready summary of a modal analysis (SI units, frequencies in Hz and rad/s).

    Parameters
    ----------
    result : ModalAnalysis

    Returns
    -------
    dict
        ``{"rigid_body_modes": 6, "modes": [{"frequency_hz": ..., "label": ...}, ...], ...}``
        with the elastic modes only in ``modes``, ascending.
    """
    model, modes = result.model, result.modes
    mass, centre, inertia = model.mass_properties()
    masses, units = modal_mass_at_unit_displacement(modes.shapes)
    body = result.config.carbody
    shares = result.energy_shares
    return {
        "schema": SCHEMA,
        "source": source_label(result.config.source),
        "model": {
            "type": body.model,
            "theory": getattr(model, "theory", "shell"),
            "elements": _element_count(model),
            "nodes": len(model.mesh.nodes),
            "dof": 6 * len(model.mesh.nodes),
            "length": body.length,
            "mass": mass,
            "centre_of_mass": centre.tolist(),
            "inertia": inertia.tolist(),
        },
        "units": {
            "frequency_hz": "Hz",
            "omega": "rad/s",
            "modal_mass": "kg, or kg m^2 where modal_mass_unit says so",
            "mass": "kg",
            "length": "m",
            "inertia": "kg m^2",
        },
        "solver": modes.solver,
        "rigid_body_modes": modes.n_rigid,
        "rigid_body_residual": result.rigid_body_residual,
        "modes": [
            {
                "mode": modes.n_rigid + i + 1,
                "frequency_hz": float(modes.frequency_hz[i]),
                "omega": float(modes.omega[i]),
                "label": modes.labels[i],
                "modal_mass": float(masses[i]),
                "modal_mass_unit": units[i],
                "energy_shares": {k: float(v[i]) for k, v in shares.items()},
            }
            for i in range(len(modes.omega))
        ],
        "seconds": result.seconds,
    }


def format_modes_table(summary):
    """Plain-text table of a :func:`modes_summary`: mode, frequency, label, modal mass."""
    m = summary["model"]
    lines = [
        f"carbody: {m['type']} ({m['theory']}), {m['elements']} elements, {m['dof']} DOF, "
        f"length {m['length']:g} m, mass {m['mass']:.1f} kg",
        f"rigid-body modes: {summary['rigid_body_modes']} "
        f"(|K R| / (|K| |R|) = {summary['rigid_body_residual']:.1e})",
        "",
        f"{'mode':>4}  {'frequency (Hz)':>14}  {'label':<36} {'modal mass':>16}",
    ]
    for mode in summary["modes"]:
        lines.append(
            f"{mode['mode']:>4}  {mode['frequency_hz']:>14.4f}  {mode['label']:<36} "
            f"{mode['modal_mass']:>10.4g} {mode['modal_mass_unit']}"
        )
    lines.append("")
    lines.append("modal mass: generalised mass of the shape scaled to a largest translation of 1 m")
    lines.append("(1 rad of rotation for a mode without translation, then in kg m^2)")
    return "\n".join(lines)
