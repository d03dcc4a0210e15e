"""The FE-solve cache: hits and misses by content, exact read-back, corrupt entries recomputed."""

import numpy as np
import pytest

import studies.models.cache as cache
from studies.analyses.device_variants import device_ride
from studies.config import parse_config
from studies.models.cache import cached_modal_analysis, cached_reduced_body, modes_key, reduced_key
from studies.models.reduced_body import reduce_config

BEAM = {
    "carbody": {"beam": {"elements": 30}, "reduction": {"n_modes": 6}},
    "analysis": {"n_modes": 8},
    "vehicle": {"carbody": {"modes": "fe"},
                "devices": [{"x": 12.25, "mass": 4500.0, "stiffness": 1.6e5, "damping": 8e3,
                             "inertance": 2000.0}]},
    "track": {"speeds_kmh": [250.0]},
    "response": {"lines": 200},
}


def edited(path, value, data=BEAM):
    """A deep copy of ``data`` with ``value`` at the dotted ``path`` (dicts only)."""
    import copy

    data = copy.deepcopy(data)
    *head, last = path.split(".")
    node = data
    for key in head:
        node = node.setdefault(key, {})
    node[last] = value
    return parse_config(data)




def test_hit_returns_the_solved_modes_exactly(tmp_path, solves):
    config = parse_config(BEAM)
    count = cache.solve_count()
    cold = cached_modal_analysis(config, tmp_path)
    warm = cached_modal_analysis(config, tmp_path)
    assert solves == [8] and cache.solve_count() == count + 1
    for name in ("omega", "shapes", "rigid_body_shapes"):
        np.testing.assert_array_equal(getattr(warm.modes, name), getattr(cold.modes, name))
    assert warm.modes.labels == cold.modes.labels and warm.modes.solver == cold.modes.solver
    assert list(warm.energy_shares) == list(cold.energy_shares)
    for kind, share in cold.energy_shares.items():
        np.testing.assert_array_equal(warm.energy_shares[kind], share)
    assert warm.model.K.shape == cold.model.K.shape and "cache_read" in warm.seconds


def test_vehicle_and_reduction_edits_do_not_resolve_the_carbody(tmp_path, solves):
    config = parse_config(BEAM)
    body = cached_reduced_body(config, tmp_path)
    assert solves == [8]
    # a vehicle parameter: the same reduced body, not even a new reduction
    stiffer = edited("vehicle.bogies.secondary_stiffness", 5.0e5)
    assert reduced_key(stiffer) == reduced_key(config)
    assert cached_reduced_body(stiffer, tmp_path).source["cache_key"] == body.source["cache_key"]
    # a reduction key (seat position): a new reduction of the cached modes
    seats = edited("carbody.reduction.seat_y", 0.8)
    assert modes_key(seats, 8) == modes_key(config, 8)
    assert reduced_key(seats) != reduced_key(config)
    moved = cached_reduced_body(seats, tmp_path)
    assert solves == [8]
    reference, _ = reduce_config(seats)  # solved from scratch
    np.testing.assert_array_equal(moved.point_positions, reference.point_positions)
    np.testing.assert_array_equal(moved.point_shapes, reference.point_shapes)
    # a carbody parameter solves again
    cached_reduced_body(edited("carbody.beam.EI_vertical", 3.0e9), tmp_path)
    assert solves == [8, 8]


def test_cached_body_gives_the_ride_of_a_fresh_solve_bit_for_bit(tmp_path):
    config = parse_config(BEAM)
    cold = cached_reduced_body(config, tmp_path)
    warm = cached_reduced_body(config, tmp_path)
    reference, _ = reduce_config(config)
    for name in ("frequency_hz", "damping_ratio", "modal_mass", "point_positions",
                 "point_shapes", "centre_of_mass", "inertia", "node_shapes"):
        np.testing.assert_array_equal(getattr(warm, name), getattr(reference, name))
        np.testing.assert_array_equal(getattr(cold, name), getattr(reference, name))
    assert warm.point_names == reference.point_names and warm.mass == reference.mass
    assert device_ride(config, "PIB", reduced=warm) == device_ride(config, "PIB",
                                                                   reduced=reference)


def test_a_file_not_read_by_the_model_is_not_in_the_key():
    config = parse_config(BEAM)
    shell_edit = edited("carbody.shell.element_size", 0.5)  # a beam body: shell keys unused
    assert modes_key(shell_edit, 8) == modes_key(config, 8)
    assert modes_key(config, 9) != modes_key(config, 8)


def test_a_mesh_body_is_keyed_by_the_bytes_of_its_file(tmp_path):
    from studies.config import load_config

    (tmp_path / "body.yaml").write_text("carbody: {model: mesh, mesh: {file: panel.obj}}\n")
    (tmp_path / "panel.obj").write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n")
    config = load_config(tmp_path / "body.yaml")
    before = modes_key(config, 8)
    (tmp_path / "panel.obj").write_text("v 0 0 0\nv 2 0 0\nv 1 1 0\nf 1 2 3\n")
    assert modes_key(config, 8) != before  # same file name, another mesh


@pytest.mark.parametrize("damage", ["truncate", "garbage", "empty", "foreign"])
def test_corrupt_entry_is_recomputed(tmp_path, solves, damage, caplog):
    config = parse_config(BEAM)
    cold = cached_modal_analysis(config, tmp_path)
    (entry,) = (tmp_path / "modes").glob("*.npz")
    data = entry.read_bytes()
    if damage == "truncate":
        entry.write_bytes(data[: len(data) // 2])
    elif damage == "garbage":
        entry.write_bytes(data[:100] + bytes(len(data) - 200) + data[-100:])
    elif damage == "empty":
        entry.write_bytes(b"")
    else:  # the entry of another body under this name
        other = edited("carbody.beam.EI_vertical", 3.0e9)
        cached_modal_analysis(other, tmp_path)
        entry.write_bytes((tmp_path / "modes" / f"{modes_key(other, 8)}.npz").read_bytes())
    again = cached_modal_analysis(config, tmp_path)
    assert len(solves) == (3 if damage == "foreign" else 2)
    assert "recomputing" in caplog.text
    np.testing.assert_array_equal(again.modes.omega, cold.modes.omega)
    cached_modal_analysis(config, tmp_path)  # the rewritten entry is whole again
    assert len(solves) == (3 if damage == "foreign" else 2)


def test_corrupt_reduced_entry_is_recomputed(tmp_path, caplog):
    config = parse_config(BEAM)
    cold = cached_reduced_body(config, tmp_path)
    (npz,) = (tmp_path / "reduced").glob("*.npz")
    npz.write_bytes(npz.read_bytes()[:-50])
    again = cached_reduced_body(config, tmp_path)
    assert "recomputing" in caplog.text
    np.testing.assert_array_equal(again.point_shapes, cold.point_shapes)


def test_dof_mismatch_is_recomputed(tmp_path, solves, monkeypatch, caplog):
    from studies.models.carbody import build_model

    config = parse_config(BEAM)
    cached_modal_analysis(config, tmp_path)
    finer = edited("carbody.beam.elements", 31)  # as if the mesher had changed
    monkeypatch.setattr(cache, "build_model", lambda c: build_model(finer))
    cached_modal_analysis(config, tmp_path)
    assert "has 186 DOF, the model 192" in caplog.text and len(solves) == 2
