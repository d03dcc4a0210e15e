"""The coupled vertical vehicle model: modal carbody, bogies, underframe devices, track.

Layout, one job per module:

- ``parameters``: the vehicle's data (modal carbody, bogies, suspensions, devices);
  ``reduced_carbody``: a reduced FE body (reduction's exchange file) as the vehicle's carbody;
- ``vehicle``: its second-order equations M q'' + C q' + K q = E_k u + E_c u' + B_f f;
- ``state_space``: first-order form, outputs, closing the loop;
- ``track``: track irregularity spectra and their shaping filters; ``track_realisation``:
  seeded random profiles; ``delays``: wheelset delays, exact and Pade; ``track_model``: the
  track as a state-space model for LQG design;
- ``spectral``: the frequency grid, the one quadrature of a one-sided PSD (RMS, line
  amplitudes, the two spectral conventions) and the track input PSD;
- ``pseudo_excitation``: output spectra and covariances on a random track (PEM); ``ride``:
  spectra, RMS and comfort of a vehicle over a speed range; ``ride_objectives``: the ride
  objectives the tunings minimise;
- ``comfort``: Sperling index, EN 12299 / ISO 2631 weightings;
- ``simulate``: time-domain response, semi-active control realised by an adjustable damper and
  inerter; ``realisation``: linear against realised semi-active ride on a random track, with
  the statistical error of its RMS values (``sample_statistics``);
- ``control``: LQR, Kalman filter, LQG, realisability, on ``riccati`` (the Riccati
  equations), ``controllability`` (staircase and PBH tests) and ``semi_active`` (clipping a
  demanded force to what a damper or inerter can give, and its power);
- ``device_lqr``: Wang et al. 2022's LQR of the device force; ``lqg_suspension``: Khadanga and
  Lee's LQG active secondary suspension;
- ``device_tuning``: passive tuning of one underframe device's k, c, b from one open-loop solve;
  ``lqr_tuning``: fast per-speed tuning of Wang et al. 2022's LQR weights (global start and
  bounded Nelder-Mead on its eq. (37)); ``lqr_swarm_tuning``: the paper's own particle swarm
  of the same objective (``swarm``);
- ``checks``: the errors and input checks the modules share.

Depends on :mod:`fem` (closed-form beam modes); used by :mod:`studies`.
"""

from .comfort import comfort_index_vertical, sperling_index, sperling_index_from_psd, weighted_rms
from .control import ControlError, kalman_gain, lqg, lqr, output_weights
from .delays import delay_response, pade_delay, wheelset_delays
from .device_tuning import device_response, tune_passive
from .parameters import Bogie, Device, ModalCarbody, Suspension, Vehicle, beam_modal_carbody
from .pseudo_excitation import frequency_response, pseudo_excitation_psd
from .ride_objectives import ride_objective
from .simulate import simulate, simulate_clipped, wheelset_inputs
from .spectral import rms_from_psd
from .state_space import StateSpace, vehicle_state_space, with_controller, with_state_feedback
from .swarm import particle_swarm
from .track import TrackSpectrum, track_spectrum
from .track_realisation import track_realisation
from .vehicle import vehicle_matrices

__all__ = [
    "Bogie",
    "ControlError",
    "Device",
    "ModalCarbody",
    "StateSpace",
    "Suspension",
    "TrackSpectrum",
    "Vehicle",
    "beam_modal_carbody",
    "comfort_index_vertical",
    "delay_response",
    "device_response",
    "frequency_response",
    "kalman_gain",
    "lqg",
    "lqr",
    "output_weights",
    "pade_delay",
    "particle_swarm",
    "pseudo_excitation_psd",
    "ride_objective",
    "rms_from_psd",
    "simulate",
    "simulate_clipped",
    "sperling_index",
    "sperling_index_from_psd",
    "track_realisation",
    "track_spectrum",
    "tune_passive",
    "vehicle_matrices",
    "vehicle_state_space",
    "weighted_rms",
    "wheelset_delays",
    "wheelset_inputs",
    "with_controller",
    "with_state_feedback",
]
