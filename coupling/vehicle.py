"""Second-order equations of the vertical vehicle: M q'' + C q' + K q = E_k u + E_c u' + B_f f.

Generalised coordinates ``q``, in this order: carbody bounce z_b (m) and pitch theta_b (rad),
the N modal coordinates of the carbody, bounce and pitch of each bogie (front first), and the
bounce of each underframe device. ``u`` are the vertical track profiles under the wheelsets
(m, front first); ``f`` are control forces (N) of the actuators.

Every suspension element joins two points whose vertical displacements are rows ``T`` of
displacement per coordinate; a spring k, damper c and inerter b between points a and b add
``k (T_a - T_b)^T (T_a - T_b)`` to K (likewise c to C, b to M). A primary suspension joins a
bogie point to the track: it adds ``k T^T T`` to K and ``k T^T`` to E_k. Built this way the
matrices are symmetric for any number of modes, bogies and devices, and the inerter's mass
coupling comes out right by construction (Wang et al. 2022 print theirs with errors, see
docs/papers.md).
"""

from dataclasses import dataclass

import numpy as np

__all__ = ["VehicleMatrices", "vehicle_matrices", "ACTUATOR_KINDS"]

ACTUATOR_KINDS = ("device", "secondary")


@dataclass(frozen=True)
class VehicleMatrices:
    """Mass, damping and stiffness matrices and input matrices of a vehicle.

    Attributes
    ----------
    vehicle : Vehicle
    M, C, K : (n_q, n_q) float
        kg, N s/m, N/m (with the corresponding rotational and modal units).
    E_k, E_c : (n_q, n_wheelsets) float
        Generalised forces per m of track profile and per m/s of its rate.
    names : tuple of str
        Name of each coordinate.
    """

    vehicle: object
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    E_k: np.ndarray
    E_c: np.ndarray
    names: tuple

    @property
    def n_q(self):
        """Number of generalised coordinates."""
        return len(self.names)

    def index(self, name):
        """Position of a named coordinate, e.g. ``"z_b"``, ``"q_1"``, ``"z_bogie_2"``."""
        return self.names.index(name)

    def carbody_row(self, x):
        """(len(x), n_q) vertical displacement of carbody points per coordinate."""
        x = np.atleast_1d(np.asarray(x, float))
        return self._carbody_rows(x, self.vehicle.carbody.shapes_at(x))

    def _carbody_rows(self, x, shapes):
        """Rows of points at ``x`` (n,) whose mode-shape values are ``shapes`` (n_modes, n)."""
        body = self.vehicle.carbody
        T = np.zeros((len(x), self.n_q))
        T[:, 0] = 1.0
        T[:, 1] = body.x_centre - x
        T[:, 2 : 2 + body.n_modes] = np.asarray(shapes, float).reshape(body.n_modes, len(x)).T
        return T

    def seat_rows(self, kind, i, x):
        """Where suspension ``kind`` number ``i`` (0-based) at ``x`` acts on the carbody.

        Returns
        -------
        weights : (n_points,) float
        rows : (n_points, n_q) float
            Vertical displacement of each attachment point per coordinate.
        split : bool
            See :class:`coupling.parameters.Seat`.
        """
        seat = self.vehicle.carbody.seats.get((kind, i))
        if seat is None:
            return np.ones(1), self.carbody_row(x), False
        T = self._carbody_rows(np.asarray(seat.x, float), seat.shapes)
        return np.asarray(seat.weights, float), T, seat.split

    def seat_row(self, kind, i, x):
        """(n_q,) weighted mean vertical displacement of the seat (see :meth:`seat_rows`)."""
        weights, rows, _ = self.seat_rows(kind, i, x)
        return weights @ rows

    def unit_row(self, name):
        """(n_q,) row selecting one coordinate."""
        T = np.zeros(self.n_q)
        T[self.index(name)] = 1.0
        return T

    def bogie_point_row(self, j, x):
        """(n_q,) vertical displacement of the frame of bogie j (0-based) at body position x."""
        bogie = self.vehicle.bogies[j]
        T = self.unit_row(f"z_bogie_{j + 1}")
        T[self.index(f"theta_bogie_{j + 1}")] = bogie.x - x
        return T

    def actuator_matrix(self, kind, indices=None):
        """(n_q, n_actuators) generalised forces of unit actuator forces.

        Parameters
        ----------
        kind : {"device", "secondary"}
            A force across an underframe device (up on the carbody, down on the device), or
            across a bogie's secondary suspension (up on the carbody, down on the bogie).
        indices : sequence of int, optional
            Which devices or bogies (0-based); all by default.
        """
        v = self.vehicle
        if kind == "device":
            count, x, other = len(v.devices), [d.x for d in v.devices], "z_device_{}"
        elif kind == "secondary":
            count, x, other = len(v.bogies), [b.x for b in v.bogies], "z_bogie_{}"
        else:
            raise ValueError(f"actuator kind must be one of {ACTUATOR_KINDS}, got {kind!r}")
        indices = range(count) if indices is None else list(indices)
        columns = []
        for i in indices:
            if not 0 <= i < count:
                raise ValueError(f"no {kind} number {i + 1}: the vehicle has {count}")
            columns.append(self.seat_row(kind, i, x[i]) - self.unit_row(other.format(i + 1)))
        if not columns:
            raise ValueError(f"the vehicle has no {kind} to put an actuator on")
        return np.array(columns).T


def _coordinate_names(vehicle):
    names = ["z_b", "theta_b"] + [f"q_{i + 1}" for i in range(vehicle.carbody.n_modes)]
    for j in range(len(vehicle.bogies)):
        names += [f"z_bogie_{j + 1}", f"theta_bogie_{j + 1}"]
    names += [f"z_device_{d + 1}" for d in range(len(vehicle.devices))]
    return tuple(names)


def vehicle_matrices(vehicle):
    """Assemble the second-order equations of a vehicle.

    Parameters
    ----------
    vehicle : Vehicle

    Returns
    -------
    VehicleMatrices
    """
    body = vehicle.carbody
    if not vehicle.bogies:
        raise ValueError("the vehicle needs at least one bogie")
    for kind, items in (("bogie", vehicle.bogies), ("device", vehicle.devices)):
        for i, item in enumerate(items):
            if not 0.0 <= item.x <= body.length:
                raise ValueError(
                    f"{kind} {i + 1} at x = {item.x:g} m is outside the carbody "
                    f"(0 <= x <= {body.length:g} m)"
                )
    names = _coordinate_names(vehicle)
    n_q, n_w = len(names), 2 * len(vehicle.bogies)
    empty = VehicleMatrices(vehicle, None, None, None, None, None, names)
    M, C, K = np.zeros((n_q, n_q)), np.zeros((n_q, n_q)), np.zeros((n_q, n_q))
    E_k, E_c = np.zeros((n_q, n_w)), np.zeros((n_q, n_w))

    n = body.n_modes
    modes = slice(2, 2 + n)
    M[0, 0], M[1, 1] = body.mass, body.pitch_inertia
    M[modes, modes] = np.diag(body.modal_masses)
    C[modes, modes] = np.diag(2.0 * body.damping_ratios * body.omega * body.modal_masses)
    K[modes, modes] = np.diag(body.omega**2 * body.modal_masses)

    def connect(T_a, T_b, k, c, b=0.0):
        dT = T_a - T_b
        outer = np.outer(dT, dT)
        K[:] += k * outer
        C[:] += c * outer
        M[:] += b * outer

    def connect_seat(kind, i, x, T_b, k, c, b=0.0):
        weights, rows, split = empty.seat_rows(kind, i, x)
        if split:
            for w, row in zip(weights, rows, strict=True):
                connect(row, T_b, w * k, w * c, w * b)
        else:
            connect(weights @ rows, T_b, k, c, b)

    wheel = 0
    for j, bogie in enumerate(vehicle.bogies):
        z, theta = empty.index(f"z_bogie_{j + 1}"), empty.index(f"theta_bogie_{j + 1}")
        M[z, z], M[theta, theta] = bogie.mass, bogie.pitch_inertia
        connect_seat("secondary", j, bogie.x, empty.unit_row(f"z_bogie_{j + 1}"),
                     bogie.secondary.stiffness, bogie.secondary.damping)
        for x_w in (bogie.x - bogie.half_wheelbase, bogie.x + bogie.half_wheelbase):
            T = empty.bogie_point_row(j, x_w)
            connect(T, np.zeros(n_q), bogie.primary.stiffness, bogie.primary.damping)
            E_k[:, wheel] = bogie.primary.stiffness * T
            E_c[:, wheel] = bogie.primary.damping * T
            wheel += 1
    for d, device in enumerate(vehicle.devices):
        i = empty.index(f"z_device_{d + 1}")
        M[i, i] = device.mass
        connect_seat("device", d, device.x, empty.unit_row(f"z_device_{d + 1}"),
                     device.stiffness, device.damping, device.inertance)
    return VehicleMatrices(vehicle, M, C, K, E_k, E_c, names)
