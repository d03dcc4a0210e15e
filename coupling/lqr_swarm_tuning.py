"""Wang et al. 2022's own tuning of its LQR weights: a particle swarm of its eq. (37), one speed.

Section 3 of the paper: 80 particles over 300 iterations, inertia 0.58, acceleration 1.52, each
of (q1, q2, q3) searched in [1e-6, 1e6] in log scale. :class:`DeviceWeightsObjective` is
picklable, so an executor's ``map`` can evaluate the particles of an iteration with the same
result. The fast search of the same objective at every speed is
:func:`coupling.lqr_tuning.tune_lqr_weights`.
"""

import numpy as np

from .control import ControlError
from .device_lqr import lqr_device_gain, lqr_device_plant
from .pseudo_excitation import feedback_response
from .spectral import frequency_grid, rms_from_psd, track_input_psd
from .swarm import particle_swarm
from .track import track_spectrum

__all__ = ["DeviceWeightsObjective", "tune_device_weights"]


class DeviceWeightsObjective:
    """Wang et al. 2022's eq. (37) for LQR weights (q1, q2, q3): picklable, for any executor's map.

    The sum over the outputs of eq. (26) (z_b'' of the rigid-body bounce, theta_b'', z_3'', the
    rows of :data:`coupling.device_lqr.LQR_OUTPUTS`) of the closed-loop RMS over the passive (no
    force) RMS; a design the LQR refuses (:func:`coupling.device_lqr.lqr_device_design`) is
    infinitely bad.
    """

    def __init__(self, plant, responses, omega, track_psd, form, input_weight):
        self.plant, self.responses = plant, responses
        self.omega, self.track_psd = omega, track_psd
        self.form, self.input_weight = form, input_weight
        self.reference = self.rms(responses.Y_track)

    def rms(self, outputs):
        """RMS of the first three outputs, from responses per unit track amplitude."""
        return rms_from_psd(self.omega, np.abs(outputs[:, :3]) ** 2 * self.track_psd[:, None])

    def __call__(self, weights):
        """The objective at ``weights`` (q1, q2, q3); ``inf`` for a failed design."""
        try:
            gain = lqr_device_gain(None, weights, self.form, self.input_weight, self.plant)
        except ControlError:
            return np.inf
        return float(np.sum(self.rms(self.responses.closed_loop(gain)) / self.reference))


def tune_device_weights(matrices, kmh, form="correct", input_weight=1e-12, n_particles=80,
                        n_iterations=300, seed=0, convention="physical", spectrum=None,
                        map=None):
    """Particle-swarm tuning of Wang et al. 2022's LQR weights (q1, q2, q3) at one speed.

    Wang et al. 2022 section 3: 80 particles, 300 iterations, inertia 0.58, acceleration 1.52, each
    weight between 1e-6 and 1e6 searched in log scale; the objective is its eq. (37)
    (:class:`DeviceWeightsObjective`). ``map`` evaluates the particles of an iteration, e.g.
    ``ex.map`` of a studies.analyses.executor: local processes or a Dask cluster, same result.

    Returns
    -------
    coupling.swarm.SwarmResult
    """
    spectrum = spectrum or track_spectrum("german_low")
    plant = lqr_device_plant(matrices)
    x = matrices.vehicle.wheelset_x
    v = kmh / 3.6
    omega, _ = frequency_grid((0.3, 100.0), 2500)
    S = track_input_psd(spectrum, omega, v, convention)
    objective = DeviceWeightsObjective(plant, feedback_response(plant, omega, (x - x[0]) / v),
                                       omega, S, form, input_weight)
    return particle_swarm(objective, [1e-6] * 3, [1e6] * 3, n_particles=n_particles,
                          n_iterations=n_iterations, inertia=0.58, acceleration=1.52,
                          log_scale=True, seed=seed, map=map)
