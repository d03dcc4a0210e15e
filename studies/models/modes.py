"""The modal-analysis study: free-free modes of the configured carbody, as a table and JSON."""

import dataclasses
import logging
import time
from dataclasses import dataclass

import numpy as np

from fem.eigen import ZERO_FREQUENCY_HZ, Modes, free_free_modes, modal_mass_at_unit_displacement
from fem.labels import DOF_GROUPS, energy_shares, labels_from_shares

from ..config import source_label
from ..errors import ConfigError
from .carbody import build_model

__all__ = ["MECHANISM", "ModalAnalysis", "external_modes", "modal_analysis", "modes_summary",
           "require_no_mechanism",
           "format_modes_table"]

SCHEMA = "carbody.modes/1"


log = logging.getLogger(__name__)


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


MECHANISM = "mechanism (zero frequency)"


def require_no_mechanism(modes):
    """Raise ConfigError if the modes hold zero-frequency motions besides the six rigid ones.

    ``carbody modes`` reports such modes (labelled :data:`MECHANISM`); every study that
    couples the body to a vehicle refuses it: a body that falls apart has no ride comfort.
    """
    n = modes.n_mechanisms
    if n:
        raise ConfigError(
            f"carbody: {n} elastic mode(s) below {ZERO_FREQUENCY_HZ:g} Hz besides the six "
            "rigid-body modes: the body is a mechanism (parts that do not connect, or mesh "
            "facets that share no vertices); for an imported mesh set carbody.mesh."
            "merge_vertices: true, else connect the parts (carbody modes lists them)")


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
    if config.carbody.modes_file:
        modes = external_modes(config, model, R)
    else:
        n_max = model.K.shape[0] - R.shape[1] - 1
        if config.analysis.n_modes > n_max:
            raise ConfigError(f"analysis.n_modes (or carbody.reduction.n_modes): "
                              f"{config.analysis.n_modes} modes asked, the model has "
                              f"{model.K.shape[0]} DOF: at most {n_max} elastic modes")
        modes = free_free_modes(model.K, model.M, R, n_modes=config.analysis.n_modes)
    shares = _energy_shares(model, modes)
    labels = labels_from_shares(np.column_stack(list(shares.values())), shares)
    labels = tuple(MECHANISM if f < ZERO_FREQUENCY_HZ else label
                   for f, label in zip(modes.frequency_hz, labels, strict=True))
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


def external_modes(config, model, rigid_body_modes):
    """The modes of ``carbody.modes_file`` (CalculiX ``.frd``) on this model, nodes checked.

    CalculiX solves a shell deck on solids it expands the shells into, and writes the results
    at the expanded nodes, half a thickness either side of each shell node (several pairs where
    panels meet at a fold). Each of the file's nodes is matched to the model node nearest to
    it, which must be within half the largest shell thickness (and the file's six printed
    digits); every model node must get at least one, and its translation is their mean: the
    mid-surface's. The file's first six modes must be the rigid-body modes of a free-free step
    (below 1 % of the seventh); the next ``analysis.n_modes`` are completed and normalised on
    this model (fem.external_modes.modes_from_translations).

    Returns
    -------
    fem.eigen.Modes
    """
    from scipy.spatial import cKDTree

    from fem.deck import UNITS, DeckError
    from fem.external_modes import modes_from_translations
    from fem.frd_reader import read_frd_modes

    from ..config.schema import config_path

    body = config.carbody
    key = "carbody.modes_file"
    if body.model == "beam":
        raise ConfigError(f"{key}: modes from a .frd file need a shell, mesh or deck body, "
                          f"got carbody.model: beam")
    path = config_path(config, body.modes_file)
    try:
        frd = read_frd_modes(path)
    except DeckError as e:
        raise ConfigError(f"{key}: {e}") from e
    for name, values in (("coordinates", frd.coordinates), ("frequencies", frd.frequency_hz),
                         ("displacements", frd.displacements)):
        if not np.all(np.isfinite(values)):
            raise ConfigError(f"{key}: {path.name}: its {name} are not all finite numbers")
    nodes = np.asarray(model.mesh.nodes, float)
    scale, shift = 1.0, np.zeros(3)
    if body.model == "deck":
        from ..config.deck_file import configured_deck
        from ..config.mesh_file import mesh_extent

        deck, _ = configured_deck(config)
        scale = UNITS[body.deck.units][0]
        shift[0] = mesh_extent(deck.mesh)[0]
    thickness = max(float(np.max(s.membrane_thickness)) for s in model.sections.values())
    size = float(np.ptp(nodes, axis=0).max())
    reach = 0.5 * thickness * 1.01 + 1e-4 * size
    distance, nearest = cKDTree(nodes).query(frd.coordinates * scale - shift)
    far = int(np.argmax(distance))
    if distance[far] > reach:
        raise ConfigError(f"{key}: node {int(frd.node_ids[far])} of {path.name} is "
                          f"{distance[far]:.3g} m from the model's nearest node (more than half "
                          f"a shell thickness): not this model's modes")
    counts = np.bincount(nearest, minlength=len(nodes))
    if np.any(counts == 0):
        bare = int(np.flatnonzero(counts == 0)[0])
        raise ConfigError(f"{key}: {path.name} has no result near the model's node at "
                          f"{np.round(nodes[bare], 4).tolist()} m ({np.count_nonzero(counts == 0)} "
                          f"of {len(nodes)} nodes without one): not this model's modes")
    f = frd.frequency_hz
    if len(f) < 7 or np.max(f[:6]) > 0.01 * f[6]:
        raise ConfigError(f"{key}: {path.name} does not start with the six rigid-body modes of a "
                          f"free-free *FREQUENCY step (its modes: {np.round(f[:7], 4).tolist()} "
                          f"Hz)")
    if np.any(np.diff(f[6:]) < 0) or np.any(f[6:] <= 0):
        raise ConfigError(f"{key}: {path.name}: its elastic frequencies must be > 0 and "
                          "ascending")
    n = config.analysis.n_modes
    if len(f) - 6 < n:
        raise ConfigError(f"analysis.n_modes: {n}, but {path.name} holds {len(f) - 6} elastic "
                          f"modes; ask ccx for more (*FREQUENCY) or fewer here")
    translations = np.zeros((n, len(nodes), 3))
    for k in range(n):
        np.add.at(translations[k], nearest, frd.displacements[6 + k])
    translations /= counts[None, :, None]
    external = modes_from_translations(model.K, model.M, rigid_body_modes, f[6:6 + n],
                                       translations)
    log.info("%s: %d modes on %d result nodes (within %.3g m of the model's); their modal mass "
             "on this model %.4g-%.4g, M-orthogonality %.1e", path.name, n, len(nearest),
             float(distance.max()), external.modal_mass.min(), external.modal_mass.max(),
             external.orthogonality)
    return external.modes
