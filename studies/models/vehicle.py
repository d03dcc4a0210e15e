"""From a validated configuration to the vertical vehicle model (coupling.parameters)."""

from coupling.parameters import Bogie, Device, Suspension, Vehicle, beam_modal_carbody
from coupling.reduced_carbody import reduced_modal_carbody

from ..config import ConfigError
from ..config.study import check_vehicle

__all__ = ["build_vehicle", "configured_devices"]


def configured_devices(config):
    """The underframe devices of ``vehicle.devices``, front first."""
    return tuple(Device(x=d.x, mass=d.mass, stiffness=d.stiffness, damping=d.damping,
                        inertance=d.inertance, name=d.name) for d in config.vehicle.devices)


def build_vehicle(config, devices=None, reduced=None):
    """The vehicle of a configuration.

    The carbody's mass defaults to the beam's (mass per length times length plus point
    masses), its pitch inertia to ``vehicle.carbody.pitch_inertia`` or, if that is null, to
    the beam's about its centre. Closed-form modes are those of the uniform beam
    (``carbody.beam.EI_vertical`` and ``mass_per_length``), with the modal mass equal to the
    carbody mass (the papers' normalisation), unless ``frequencies_hz`` prescribes them.

    Parameters
    ----------
    config : studies.config.Config
    devices : sequence of coupling.parameters.Device, optional
        Replaces the configured devices (the paper studies swap PT and PIB devices).
    reduced : reduction.export.ReducedBody, optional
        The FE carbody for ``vehicle.carbody.modes: fe`` (default: ``carbody.reduction.file``
        or a fresh solve and reduction, studies.models.reduced_body.fe_reduced_body).

    Returns
    -------
    coupling.parameters.Vehicle

    Raises
    ------
    ConfigError
        If the vehicle keys do not fit the carbody (positions off the body, ...).
    """
    check_vehicle(config)
    body, vc = config.carbody, config.vehicle
    beam = body.beam
    point_mass = sum(p.mass for p in body.point_masses)
    mass = vc.carbody.mass or beam.mass_per_length * body.length + point_mass
    pitch = vc.carbody.pitch_inertia or mass * body.length**2 / 12.0
    n_modes = 0 if vc.carbody.modes == "rigid" else vc.carbody.n_modes
    if devices is None:
        devices = configured_devices(config)
    bogie_x = vc.bogies.positions(body.length)
    try:
        if vc.carbody.modes == "fe":
            if reduced is None:
                from .reduced_body import fe_reduced_body

                reduced = fe_reduced_body(config, [d.x for d in devices])
            carbody = reduced_modal_carbody(reduced, body.length, bogie_x,
                                            [d.x for d in devices],
                                            sides=body.reduction.sides)
        else:
            carbody = beam_modal_carbody(
                mass,
                pitch,
                body.length,
                n_modes,
                # scaled so that lambda^2 / L^2 sqrt(EI / (mass / L)) is the beam's frequency
                EI=beam.EI_vertical * mass / (beam.mass_per_length * body.length),
                frequencies_hz=vc.carbody.frequencies_hz,
                damping_ratios=vc.carbody.damping_ratio,
            )
    except ValueError as e:
        raise ConfigError(f"vehicle.carbody: {e}") from e
    b = vc.bogies
    bogies = tuple(
        Bogie(
            x=x,
            mass=b.mass,
            pitch_inertia=b.pitch_inertia,
            half_wheelbase=b.half_wheelbase,
            primary=Suspension(b.primary_stiffness, b.primary_damping),
            secondary=Suspension(b.secondary_stiffness, b.secondary_damping),
        )
        for x in bogie_x
    )
    for i, bogie in enumerate(bogies):
        for x in (bogie.x - bogie.half_wheelbase, bogie.x + bogie.half_wheelbase):
            if not 0.0 <= x <= body.length:
                raise ConfigError(
                    f"vehicle.bogies: wheelset of bogie {i + 1} at x = {x:g} m is off the "
                    f"carbody (0 <= x <= {body.length:g} m); check x/semi_spacing and "
                    "half_wheelbase"
                )
    return Vehicle(carbody=carbody, bogies=bogies, devices=tuple(devices))

