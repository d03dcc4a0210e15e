"""The shell carbody beside its equivalent Timoshenko beam: which global modes agree, and why.

The equivalent beam has the section properties of the shell's cross-section ring
(fem.section_properties: EA, EI, Bredt GJ, shear stiffness from the thin-walled shear flow,
membrane thicknesses of each panel group) and the shell body's own mass per length and
inertias (non-structural mass, openings and end walls included by using the shell's total
mass). Openings are not in the section: a window belt lowers the bending and shear stiffness
of the real body, which is one of the reasons the shell's global modes come out lower.
"""

import numpy as np

from fem.carbody import beam_carbody
from fem.eigen import free_free_modes
from fem.labels import mode_labels
from fem.section_properties import thin_walled_section
from fem.shell_carbody import section_ring

from ..models.modes import modal_analysis

__all__ = ["equivalent_beam_section", "equivalent_beam_comparison", "format_comparison"]

GLOBAL_KINDS = ("vertical bending", "lateral bending", "torsion", "axial")
REASONS = {
    "vertical bending": "shear lag in the wide floor and roof, shear of the window pillars and "
                        "the openings missing from the section soften the shell",
    "lateral bending": "the same, with the side walls' window belt as the weak shear web",
    "torsion": "racking of the cross-section (no ring frames) and warping at the free ends",
    "axial": "the openings carry no axial force; the beam section is the closed ring",
}


def equivalent_beam_section(config, model):
    """BeamSection of the shell body's cross-section with the shell's mass per length."""
    body, shell = config.carbody, config.carbody.shell
    points, groups = section_ring(shell.width, shell.height, shell.corner_radius,
                                  shell.element_size)
    names = ("floor", "side", "roof", "end")
    s = model.sections
    membrane = np.array([float(s[names[g]].membrane_thickness) for g in groups])
    mass_area = np.array([float(s[names[g]].mass_per_area) for g in groups])
    rho = shell.material.rho
    section = thin_walled_section(points, mass_area / rho, shell.material.E, shell.material.nu,
                                  rho, membrane_thickness=membrane)
    mass, _, inertia = model.mass_properties()
    scale = mass / (section.mass_per_length * body.length)
    beam = section.beam_section()
    return type(beam)(**{
        **beam.__dict__,
        "mass_per_length": mass / body.length,
        "polar_inertia": inertia[0, 0] / body.length,
        "rotary_inertia_vertical": beam.rotary_inertia_vertical * scale,
        "rotary_inertia_lateral": beam.rotary_inertia_lateral * scale,
    })


def _first_of_each(labels, frequencies):
    """{(kind, order): frequency} for the labels that start with an ordinal and a kind."""
    found = {}
    for label, f in zip(labels, frequencies, strict=True):
        ordinal, _, rest = label.partition(" ")
        for kind in GLOBAL_KINDS:
            if rest.startswith(kind):
                found.setdefault((kind, int(ordinal[:-2])), float(f))
    return found


def equivalent_beam_comparison(config, result=None, n_elements=100, tolerance=0.05):
    """Compare the global modes of a shell body with those of its equivalent beam.

    Parameters
    ----------
    config : studies.config.Config
        A shell carbody.
    result : studies.models.modes.ModalAnalysis, optional
        The shell's modes, computed if not given.
    n_elements : int
        Timoshenko elements of the equivalent beam.
    tolerance : float
        Relative difference below which a mode "agrees".

    Returns
    -------
    dict
        ``{"rows": [{"kind", "order", "shell_hz", "beam_hz", "ratio", "agrees", "why"}],
        "shell_only_below_first_bending": [labels], "beam_section": {...}}``.
    """
    result = result or modal_analysis(config)
    model = result.model
    section = equivalent_beam_section(config, model)
    beam = beam_carbody(config.carbody.length, n_elements, section, theory="timoshenko")
    modes = free_free_modes(beam.K, beam.M, beam.rigid_body_modes(), n_modes=12)
    beam_modes = _first_of_each(mode_labels(beam.K, modes.shapes), modes.frequency_hz)
    shell_modes = _first_of_each(result.modes.labels, result.modes.frequency_hz)
    rows = []
    for key in sorted(beam_modes, key=beam_modes.get):
        if key not in shell_modes:
            continue
        shell_hz, beam_hz = shell_modes[key], beam_modes[key]
        ratio = shell_hz / beam_hz
        rows.append({
            "kind": key[0], "order": key[1], "shell_hz": shell_hz, "beam_hz": beam_hz,
            "ratio": ratio, "agrees": bool(abs(ratio - 1) <= tolerance),
            "why": "" if abs(ratio - 1) <= tolerance else REASONS[key[0]],
        })
    first_bending = shell_modes.get(("vertical bending", 1), np.inf)
    below = [label for label, f in zip(result.modes.labels, result.modes.frequency_hz,
                                       strict=True)
             if f < first_bending and not any(k in label for k in GLOBAL_KINDS)]
    return {
        "rows": rows,
        "shell_only_below_first_bending": below,
        "beam_section": {k: float(v) for k, v in section.__dict__.items()},
        "tolerance": tolerance,
    }


def format_comparison(comparison):
    """Plain-text table of :func:`equivalent_beam_comparison`."""
    lines = [f"{'mode':<22}{'shell Hz':>10}{'beam Hz':>10}{'ratio':>8}  verdict"]
    for r in comparison["rows"]:
        name = f"{r['order']}. {r['kind']}"
        verdict = "agrees" if r["agrees"] else f"differs: {r['why']}"
        lines.append(f"{name:<22}{r['shell_hz']:>10.3f}{r['beam_hz']:>10.3f}"
                     f"{r['ratio']:>8.3f}  {verdict}")
    below = comparison["shell_only_below_first_bending"]
    lines.append(f"\nshell-only modes below the first vertical bending: {len(below)}"
                 + (f" ({', '.join(below)})" if below else ""))
    return "\n".join(lines)
