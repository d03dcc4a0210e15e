"""A reduced FE carbody (reduction.export.ReducedBody) as the vehicle model's ModalCarbody.

The vertical model reads the vertical component ``uz`` of each mode at the attachment points:

- a bogie's secondary suspension acts on its two seats ``secondary_J_left`` and
  ``secondary_J_right``: ``sides="average"`` puts the spring on their mean motion,
  ``sides="both"`` splits it into two springs of half the stiffness and damping, one per seat
  (antisymmetric modes such as torsion then feel the suspension, as if the bogie did not roll);
- a device hangs on the mean motion of its four hangers ``device_D_hanger_1..4``;
- accelerations and displacements at any other x come from the floor centreline points
  ``floor_NNN``, interpolated linearly between them (the points include the body centre, the
  bogie centres and the devices, so the usual outputs are read exactly).

Groups are matched to the vehicle's bogies and devices by position (within 1 mm).
"""

import numpy as np

from .parameters import ModalCarbody, Seat

__all__ = ["SIDES", "reduced_modal_carbody"]

SIDES = ("average", "both")
_MATCH = 1e-3  # m


def _groups(body, prefix):
    """{group number: [point indices]} of points named ``prefix{N}_...``."""
    groups = {}
    for k, name in enumerate(body.point_names):
        if name.startswith(prefix):
            number = name[len(prefix):].split("_", 1)[0]
            if number.isdigit():
                groups.setdefault(int(number), []).append(k)
    return groups


def _seat(body, x, prefix, what, modes, split):
    groups = _groups(body, prefix)
    found = {n: idx for n, idx in groups.items()
             if abs(body.point_positions[idx, 0].mean() - x) <= _MATCH}
    if not found:
        have = ", ".join(f"{body.point_positions[idx, 0].mean():g}"
                         for _, idx in sorted(groups.items())) or "none"
        raise ValueError(f"the reduced body has no {what} attachment points at x = {x:g} m "
                         f"(it has them at x = {have} m); reduce it with this vehicle")
    idx = found[min(found)]
    return Seat(x=body.point_positions[idx, 0].copy(), weights=np.full(len(idx), 1 / len(idx)),
                shapes=body.point_shapes[idx, 2, :][:, modes].T, split=split)


def reduced_modal_carbody(body, length, bogie_x, device_x=(), sides="average", modes=None,
                          pitch_inertia=None):
    """The vertical ModalCarbody of a reduced body.

    Parameters
    ----------
    body : reduction.export.ReducedBody
    length : float, m
    bogie_x : sequence of float, m
        Bogie centres of the vehicle, front first.
    device_x : sequence of float, m
        Device positions of the vehicle.
    sides : {"average", "both"}
    modes : sequence of int, optional
        Which of the body's modes to keep (all by default).
    pitch_inertia : float, kg m^2, optional
        Overrides the body's ``inertia[1, 1]``.

    Returns
    -------
    ModalCarbody
    """
    if sides not in SIDES:
        raise ValueError(f"sides must be one of {SIDES}, got {sides!r}")
    modes = np.arange(body.n_modes) if modes is None else np.asarray(modes, int)
    floor = [k for k, n in enumerate(body.point_names) if n.startswith("floor_")]
    floor = sorted(floor, key=lambda k: body.point_positions[k, 0])
    floor_x = body.point_positions[floor, 0]
    floor_z = body.point_shapes[floor, 2, :][:, modes].T  # (n_modes, n_floor)

    def shapes(x):
        if not floor:
            raise ValueError("the reduced body has no floor_ points to read outputs at")
        return np.array([np.interp(x, floor_x, row) for row in floor_z]).reshape(len(modes), -1)

    seats = {("secondary", j): _seat(body, x, "secondary_", f"bogie {j + 1} seat", modes,
                                     sides == "both")
             for j, x in enumerate(bogie_x)}
    seats.update({("device", d): _seat(body, x, "device_", f"device {d + 1} hanger", modes,
                                       False)
                  for d, x in enumerate(device_x)})
    labels = tuple(body.labels[i] for i in modes) if body.labels else ()
    return ModalCarbody(
        mass=float(body.mass),
        pitch_inertia=float(body.inertia[1, 1] if pitch_inertia is None else pitch_inertia),
        length=float(length),
        omega=2.0 * np.pi * np.asarray(body.frequency_hz, float)[modes],
        damping_ratios=np.asarray(body.damping_ratio, float)[modes],
        modal_masses=np.asarray(body.modal_mass, float)[modes],
        shapes=shapes,
        centre_x=float(body.centre_of_mass[0]),
        labels=labels,
        seats=seats,
    )
