"""The reduced-body exchange file: a bit-for-bit round trip and clear errors on bad files."""

import numpy as np
import pytest

from reduction.export import (
    SCHEMA,
    ReducedBody,
    ReducedFileError,
    manifest_digest,
    read_reduced,
    write_reduced,
)


def body(with_nodes=False):
    rng = np.random.default_rng(7)
    n, p = 4, 3
    return ReducedBody(
        frequency_hz=np.array([8.5, 14.1, 19.8, 23.4]), damping_ratio=np.full(n, 0.02),
        modal_mass=np.ones(n), point_names=("a", "b", "c"),
        point_positions=np.array([[0.0, 1.5, 0.0], [12.25, 0.0, 0.0], [24.5, -1.5, 3.5]]),
        point_shapes=rng.standard_normal((p, 6, n)),
        mass=26000.0, centre_of_mass=np.array([12.25, 0.0, 0.0]), inertia=np.eye(3) * 1e6,
        source={"model": "beam", "config_sha256": "0" * 64},
        nodes=np.array([[0.0, -1.5, 0.0], [24.5, -1.5, 0.0], [24.5, 1.5, 0.0],
                        [0.0, 1.5, 3.5], [12.0, 0.0, 3.5]]) if with_nodes else None,
        node_shapes=rng.standard_normal((5, 6, n)) if with_nodes else None,
        labels=("1st vertical bending", "1st lateral bending", "1st torsion", "residual 1"),
        triangles=np.array([[0, 1, 2], [2, 3, 4]]) if with_nodes else None,
        lines=np.array([[0, 1]]) if with_nodes else None,
    )


@pytest.mark.parametrize("with_nodes", [False, True])
def test_round_trip_is_bit_for_bit(tmp_path, with_nodes):
    original = body(with_nodes)
    npz, manifest = write_reduced(tmp_path / "body", original)
    back = read_reduced(manifest)
    for name in ("frequency_hz", "damping_ratio", "modal_mass", "point_shapes",
                 "centre_of_mass", "inertia", "point_positions"):
        assert np.array_equal(getattr(back, name), getattr(original, name)), name
    assert back.point_names == original.point_names and back.mass == original.mass
    assert back.labels == original.labels
    if with_nodes:
        for name in ("nodes", "node_shapes", "triangles", "lines"):
            assert np.array_equal(getattr(back, name), getattr(original, name)), name
    assert not list(tmp_path.glob(".*.tmp"))


def test_a_truncated_arrays_file_is_refused(tmp_path):
    npz, manifest = write_reduced(tmp_path / "body", body())
    npz.write_bytes(npz.read_bytes()[:100])
    with pytest.raises(ReducedFileError, match="sha256 does not match"):
        read_reduced(manifest)


def test_a_foreign_manifest_is_refused(tmp_path):
    _, manifest = write_reduced(tmp_path / "body", body())
    manifest.write_text(manifest.read_text().replace(SCHEMA, "someone.else/3"))
    with pytest.raises(ReducedFileError, match="schema must be"):
        read_reduced(manifest)


def test_missing_files_are_named(tmp_path):
    with pytest.raises(ReducedFileError, match="no manifest"):
        read_reduced(tmp_path / "nothing.npz")
    npz, manifest = write_reduced(tmp_path / "body", body())
    npz.unlink()
    with pytest.raises(ReducedFileError, match="is missing"):
        read_reduced(manifest)


def test_wrong_units_are_refused(tmp_path):
    _, manifest = write_reduced(tmp_path / "body", body())
    manifest.write_text(manifest.read_text().replace("frequency: Hz", "frequency: rad/s"))
    with pytest.raises(ReducedFileError, match="units must be"):
        read_reduced(manifest)


def test_a_label_count_that_does_not_match_the_modes_is_refused(tmp_path):
    import yaml

    npz, manifest = write_reduced(tmp_path / "body", body())
    data = yaml.safe_load(manifest.read_text())
    data["labels"] = data["labels"][:2]
    manifest.write_text(yaml.safe_dump(data))
    with pytest.raises(ReducedFileError, match="manifest_sha256 does not match"):
        read_reduced(manifest)
    data["manifest_sha256"] = manifest_digest(data)  # resealed: the count is still wrong
    manifest.write_text(yaml.safe_dump(data))
    with pytest.raises(ReducedFileError, match="2 labels for 4 modes"):
        read_reduced(manifest)


def test_a_file_of_the_previous_schema_is_named_as_such(tmp_path):
    _, manifest = write_reduced(tmp_path / "body", body())
    manifest.write_text(manifest.read_text().replace(SCHEMA, "carbody.reduced/1"))
    with pytest.raises(ReducedFileError, match="older carbody: reduce the body again"):
        read_reduced(manifest)


def test_node_shapes_that_do_not_fit_the_nodes_are_refused(tmp_path):
    import dataclasses

    bad = dataclasses.replace(body(True), nodes=np.zeros((4, 3)))
    npz, manifest = write_reduced(tmp_path / "body", bad)
    with pytest.raises(ReducedFileError, match="node_shapes has shape"):
        read_reduced(manifest)
