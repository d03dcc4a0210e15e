"""Tests of studies.config: defaults, round trip, and every error path of the YAML layer."""

import copy
import dataclasses
import re
from pathlib import Path

import pytest
import yaml

from fem.carbody import PointMass
from studies.config import (
    BUILTIN_BODIES,
    DEFAULT_CONFIG_PATH,
    Config,
    ConfigError,
    builtin_config,
    config_to_dict,
    default_config,
    load_config,
    parse_config,
)
from studies.config.carbody import PROPERTY_KEYS, BeamConfig, CarbodyConfig, SectionStation


def beam(**keys):
    return {"carbody": {"beam": keys}}


def carbody(**keys):
    return {"carbody": keys}


def rejects(data, pattern):
    """parse_config(data) raises a one-line ConfigError matching ``pattern``."""
    with pytest.raises(ConfigError, match=pattern) as info:
        parse_config(data)
    assert "\n" not in str(info.value)
    return str(info.value)


def write(tmp_path, text, name="body.yaml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


# ------------------------------------------------------------------ defaults and built-in bodies
def test_shipped_default_file_equals_dataclass_defaults():
    data = yaml.safe_load(DEFAULT_CONFIG_PATH.read_text(encoding="utf-8"))
    source = str(DEFAULT_CONFIG_PATH)
    assert parse_config(data, source=source) == dataclasses.replace(Config(), source=source)


def test_load_config_none_reads_the_default_file():
    config = load_config()
    assert config == dataclasses.replace(Config(), source=str(DEFAULT_CONFIG_PATH))
    assert config.source == str(DEFAULT_CONFIG_PATH)


def test_default_config_is_the_dataclass_defaults():
    config = default_config()
    assert config == Config()
    assert config.carbody.length == 24.5
    assert config.carbody.beam.mass_per_length == pytest.approx(26000.0 / 24.5, rel=1e-15)
    assert config.analysis.n_modes == 20


def test_builtin_bodies_lists_the_defaults_directory():
    assert BUILTIN_BODIES["khadanga_beam"] == DEFAULT_CONFIG_PATH
    assert all(p.suffix == ".yaml" and p.parent == DEFAULT_CONFIG_PATH.parent
               for p in BUILTIN_BODIES.values())


@pytest.mark.parametrize("name", sorted(BUILTIN_BODIES))
def test_every_builtin_body_is_valid(name):
    config = builtin_config(name)
    assert config.source == str(BUILTIN_BODIES[name])


def test_unknown_builtin_body_suggests_closest():
    with pytest.raises(ConfigError, match=r"unknown built-in body 'khadanga_bem'; "
                                          r"did you mean 'khadanga_beam'\? available: "):
        builtin_config("khadanga_bem")


def test_empty_mapping_gives_defaults():
    assert parse_config({}) == Config(source="<string>")
    assert parse_config({}, source="x.yaml").source == "x.yaml"


def test_minimal_file_overrides_two_keys(tmp_path):
    path = write(tmp_path, "carbody:\n  beam:\n    elements: 40\nanalysis:\n  n_modes: 8\n")
    config = load_config(path)
    expected_beam = dataclasses.replace(BeamConfig(), elements=40)
    assert config.carbody == CarbodyConfig(beam=expected_beam)
    assert config.analysis.n_modes == 8
    assert config.source == str(path)


def test_null_sections_mean_defaults():
    config = parse_config({"carbody": {"beam": None, "point_masses": None}, "analysis": None})
    assert config == Config(source="<string>")


def test_config_is_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        Config().carbody.beam.elements = 3


def test_parse_config_does_not_mutate_input():
    data = beam(EI_vertical="2e9", sections=[{"x": 0.0}, {"x": 10, "GJ": 1e9}])
    before = copy.deepcopy(data)
    parse_config(data)
    assert data == before


# ------------------------------------------------------------------ round trip
FULL = {
    "carbody": {
        "length": 20.0,
        "model": "beam",
        "beam": {
            "theory": "timoshenko", "elements": 12, "EI_vertical": 1.5e9, "polar_inertia": 900.0,
            "rotary_inertia_vertical": 0.0, "section_width": 2.9, "section_height": 3.6,
            "sections": [{"x": 0.0, "mass_per_length": 1200.0},
                         {"x": 10.0, "EI_vertical": 2.0e9, "GJ": None},
                         {"x": 20.0}],
        },
        "point_masses": [
            {"x": 5.0, "mass": 3000.0, "z": -0.8, "inertia": [100, 200, 300], "name": "HVAC"},
            {"x": 20.0, "mass": 10.0},
        ],
    },
    "analysis": {"n_modes": 30},
}


def test_full_config_values():
    config = parse_config(FULL)
    b = config.carbody.beam
    assert b.theory == "timoshenko"
    assert b.rotary_inertia_vertical == 0.0
    assert b.rotary_inertia_lateral is None
    assert b.sections[1] == SectionStation(x=10.0, EI_vertical=2.0e9)
    assert config.carbody.point_masses[0] == PointMass(
        x=5.0, mass=3000.0, z=-0.8, inertia=(100.0, 200.0, 300.0), name="HVAC")
    assert isinstance(config.carbody.point_masses[0].inertia, tuple)


@pytest.mark.parametrize("data", [{}, FULL], ids=["defaults", "full"])
def test_config_to_dict_round_trips(data):
    config = parse_config(data, source="a.yaml")
    plain = config_to_dict(config)
    assert "source" not in plain
    assert parse_config(plain, source="a.yaml") == config
    assert parse_config(yaml.safe_load(yaml.safe_dump(plain)), source="a.yaml") == config


def test_config_to_dict_lists_every_key():
    plain = config_to_dict(parse_config(FULL))
    assert set(plain) == {"carbody", "analysis", "vehicle", "track", "response", "sweep",
                          "tuning"}
    assert set(plain["carbody"]) == {"length", "model", "beam", "shell", "mesh", "deck",
                                     "modes_file", "point_masses", "reduction"}
    assert set(PROPERTY_KEYS) <= set(plain["carbody"]["beam"])
    assert set(plain["carbody"]["beam"]["sections"][2]) == {"x", *PROPERTY_KEYS}
    assert plain["carbody"]["point_masses"][1]["inertia"] == [0.0, 0.0, 0.0]


# ------------------------------------------------------------------ unknown keys
@pytest.mark.parametrize(("data", "pattern"), [
    ({"carbdy": {}}, r"^carbdy: unknown key; did you mean 'carbody'\? allowed: carbody, "
                     r"analysis, vehicle, track, response, sweep, tuning$"),
    (carbody(lenght=3), r"^carbody\.lenght: unknown key; did you mean 'length'\?"),
    (beam(EI_vertcal=1), r"^carbody\.beam\.EI_vertcal: unknown key; did you mean 'EI_vertical'\? "
                         r"allowed: theory, elements, EI_vertical, "),
    (beam(sections=[{"x": 0, "gj": 1}]), r"^carbody\.beam\.sections\[0\]\.gj: unknown key; "
                                         r"did you mean 'GJ'\?"),
    (carbody(point_masses=[{"x": 0, "mass": 1}, {"x": 0, "mas": 1}]),
     r"^carbody\.point_masses\[1\]\.mas: unknown key; did you mean 'mass'\?"),
    ({"analysis": {"modes": 3}}, r"^analysis\.modes: unknown key; did you mean 'n_modes'\?"),
    ({"source": "x"}, r"^source: unknown key; allowed: carbody, analysis, vehicle, track, "
                      r"response, sweep, tuning$"),
    ({1: 2}, r"^1: unknown key; allowed: carbody, analysis, vehicle, track, response, sweep, "
             r"tuning$"),
])
def test_unknown_keys_suggest_the_closest(data, pattern):
    rejects(data, pattern)


# ------------------------------------------------------------------ types
@pytest.mark.parametrize(("data", "pattern"), [
    ({"carbody": [1]}, r"^carbody: must be a mapping, got \[1\]$"),
    (carbody(beam=3), r"^carbody\.beam: must be a mapping, got 3$"),
    ({"analysis": "n_modes: 3"}, r"^analysis: must be a mapping, got 'n_modes: 3'$"),
    (beam(sections=[5]), r"^carbody\.beam\.sections\[0\]: must be a mapping, got 5$"),
    (carbody(point_masses=["a"]), r"^carbody\.point_masses\[0\]: must be a mapping, got 'a'$"),
    (carbody(point_masses={"x": 1, "mass": 1}), r"^carbody\.point_masses: must be a list, got "),
    (beam(sections=3), r"^carbody\.beam\.sections: must be a list, got 3$"),
])
def test_mapping_and_list_expected(data, pattern):
    rejects(data, pattern)


@pytest.mark.parametrize(("inertia", "pattern"), [
    ([1, 2], r"inertia: must be a list of 3 numbers \[Ixx, Iyy, Izz\], got \[1, 2\]$"),
    (5.0, r"inertia: must be a list of 3 numbers"),
    ([1, -2, 3], r"inertia\[1\]: must be >= 0, got -2$"),
    ([1, "x", 3], r"inertia\[1\]: must be a number, got 'x'$"),
    ([1, 2, float("inf")], r"inertia\[2\]: must be a finite number, got inf$"),
])
def test_point_mass_inertia(inertia, pattern):
    rejects(carbody(point_masses=[{"x": 1, "mass": 1, "inertia": inertia}]),
            r"^carbody\.point_masses\[0\]\." + pattern)


@pytest.mark.parametrize(("raw", "expected"), [(100, 100), (100.0, 100), ("100", 100),
                                               ("1e2", 100)])
def test_integral_values_accepted_for_int(raw, expected):
    elements = parse_config(beam(elements=raw)).carbody.beam.elements
    assert elements == expected
    assert type(elements) is int
    assert type(parse_config({"analysis": {"n_modes": raw}}).analysis.n_modes) is int


@pytest.mark.parametrize(("data", "pattern"), [
    (beam(elements=100.5), r"^carbody\.beam\.elements: must be an integer, got 100\.5$"),
    (beam(elements=True), r"^carbody\.beam\.elements: must be an integer, got True$"),
    ({"analysis": {"n_modes": "ten"}}, r"^analysis\.n_modes: must be a number, got 'ten'$"),
    ({"analysis": {"n_modes": 2.5}}, r"^analysis\.n_modes: must be an integer, got 2\.5$"),
])
def test_int_fields_reject_non_integers(data, pattern):
    rejects(data, pattern)


@pytest.mark.parametrize(("data", "pattern"), [
    (beam(EI_vertical=True), r"^carbody\.beam\.EI_vertical: must be a number, got True$"),
    (carbody(length=False), r"^carbody\.length: must be a number, got False$"),
    (beam(GJ=[1]), r"^carbody\.beam\.GJ: must be a number, got \[1\]$"),
    (beam(EA="stiff"), r"^carbody\.beam\.EA: must be a number, got 'stiff'$"),
    (beam(EA=None), r"^carbody\.beam\.EA: must be a number, got None$"),
    (carbody(point_masses=[{"x": 1, "mass": 1, "y": True}]),
     r"^carbody\.point_masses\[0\]\.y: must be a number, got True$"),
])
def test_numbers_reject_bool_and_non_numbers(data, pattern):
    rejects(data, pattern)


@pytest.mark.parametrize("raw", ["1e9", "1E9", " 1e9", "+1.0e9", "1000000000"])
def test_numeric_strings_accepted(raw):
    assert parse_config(beam(EI_vertical=raw)).carbody.beam.EI_vertical == 1e9


def test_yaml_exponent_without_dot_is_read(tmp_path):
    # PyYAML (YAML 1.1) reads 1e9 and 2.18e9 as strings; they must still work
    assert yaml.safe_load("a: 1e9")["a"] == "1e9"
    config = load_config(write(tmp_path, "carbody:\n  beam:\n    EI_vertical: 1e9\n"))
    assert config.carbody.beam.EI_vertical == 1e9


@pytest.mark.parametrize("raw", [float("nan"), float("inf"), float("-inf"), "nan", "inf",
                                 "-Infinity", 10**400, "1e400"])
def test_non_finite_numbers_rejected(raw):
    rejects(beam(EI_lateral=raw), r"^carbody\.beam\.EI_lateral: must be a finite number, got ")


def test_non_finite_message_shows_the_value():
    rejects(beam(GJ=float("nan")), r"^carbody\.beam\.GJ: must be a finite number, got nan$")


@pytest.mark.parametrize("text", [".nan", ".inf", "-.inf"])
def test_yaml_non_finite_rejected(tmp_path, text):
    with pytest.raises(ConfigError, match=r"carbody\.length: must be a finite number"):
        load_config(write(tmp_path, f"carbody:\n  length: {text}\n"))


@pytest.mark.parametrize(("data", "pattern"), [
    (beam(theory=1), r"^carbody\.beam\.theory: must be a string, got 1$"),
    (carbody(model=None), r"^carbody\.model: must be a string, got None$"),
    (carbody(point_masses=[{"x": 1, "mass": 1, "name": 7}]),
     r"^carbody\.point_masses\[0\]\.name: must be a string, got 7$"),
])
def test_string_fields(data, pattern):
    rejects(data, pattern)


# ------------------------------------------------------------------ ranges and enumerations
def test_documented_example_message():
    with pytest.raises(ConfigError) as info:
        parse_config(beam(EI_vertical=-1))
    assert str(info.value) == "carbody.beam.EI_vertical: must be > 0, got -1"


POSITIVE_BEAM = ["EI_vertical", "EI_lateral", "GJ", "EA", "mass_per_length",
                 "shear_stiffness_vertical", "shear_stiffness_lateral", "polar_inertia",
                 "section_width", "section_height"]


@pytest.mark.parametrize("key", POSITIVE_BEAM)
@pytest.mark.parametrize("value", [0, -2.5])
def test_beam_positive_fields(key, value):
    rejects(beam(**{key: value}), rf"^carbody\.beam\.{key}: must be > 0, got {value}$")


@pytest.mark.parametrize("key", ["rotary_inertia_vertical", "rotary_inertia_lateral"])
def test_rotary_inertia_non_negative(key):
    assert getattr(parse_config(beam(**{key: 0})).carbody.beam, key) == 0.0
    rejects(beam(**{key: -1e-3}), rf"^carbody\.beam\.{key}: must be >= 0, got -0\.001$")


@pytest.mark.parametrize("key", ["rotary_inertia_vertical", "rotary_inertia_lateral",
                                 "polar_inertia"])
def test_box_default_inertias_accept_null(key):
    assert getattr(parse_config(beam(**{key: None})).carbody.beam, key) is None


@pytest.mark.parametrize("key", PROPERTY_KEYS)
def test_section_station_properties_checked(key):
    rows = [{"x": 0.0}, {"x": 1.0, key: -1}]
    problem = ">= 0" if key.startswith("rotary") else "> 0"
    rejects(beam(sections=rows), rf"^carbody\.beam\.sections\[1\]\.{key}: must be {problem}, "
                                 r"got -1$")


def test_section_station_property_left_out_or_null_inherits():
    station = parse_config(beam(sections=[{"x": 3.0, "GJ": None}])).carbody.beam.sections[0]
    assert station == SectionStation(x=3.0)


@pytest.mark.parametrize(("data", "pattern"), [
    (carbody(length=0), r"^carbody\.length: must be > 0, got 0$"),
    (carbody(point_masses=[{"x": 1, "mass": 0}]),
     r"^carbody\.point_masses\[0\]\.mass: must be > 0, got 0$"),
    (beam(elements=0), r"^carbody\.beam\.elements: must be between 1 and 2000000, got 0$"),
    (beam(elements=2_000_001), r"^carbody\.beam\.elements: must be between 1 and 2000000"),
    ({"analysis": {"n_modes": 0}}, r"^analysis\.n_modes: must be between 1 and 1000, got 0$"),
    ({"analysis": {"n_modes": 1001}}, r"^analysis\.n_modes: must be between 1 and 1000"),
])
def test_ranges(data, pattern):
    rejects(data, pattern)


def test_elements_and_n_modes_limits_accepted():
    assert parse_config(beam(elements=2_000_000)).carbody.beam.elements == 2_000_000
    big = {**beam(elements=200), "analysis": {"n_modes": 1000}}
    assert parse_config(big).analysis.n_modes == 1000


def test_n_modes_at_most_the_elastic_dof_count():
    # one element: 12 DOFs, 6 rigid-body modes, so at most 6 elastic modes
    assert parse_config({**beam(elements=1), "analysis": {"n_modes": 6}}).analysis.n_modes == 6
    rejects({**beam(elements=1), "analysis": {"n_modes": 7}},
            r"^analysis\.n_modes: must be <= 6\*\(elements\+1\) - 6 = 6 for "
            r"carbody\.beam\.elements = 1, got 7$")


def test_theory_enumeration():
    assert parse_config(beam(theory="timoshenko")).carbody.beam.theory == "timoshenko"
    rejects(beam(theory="timo"), r"^carbody\.beam\.theory: must be one of 'euler-bernoulli', "
                                 r"'timoshenko', got 'timo'$")


def test_unknown_model():
    rejects(carbody(model="solid"),
            r"^carbody\.model: must be one of 'beam', 'shell', 'mesh', 'deck', got 'solid'$")


@pytest.mark.parametrize("x", [-0.1, 24.6])
def test_section_x_within_length(x):
    rejects(beam(sections=[{"x": x}]),
            rf"^carbody\.beam\.sections\[0\]\.x: must be within \[0, 24\.5\] "
            rf"\(carbody\.length\), got {x}$")


@pytest.mark.parametrize("x", [-1.0, 30.0])
def test_point_mass_x_within_length(x):
    masses = [{"x": 0, "mass": 1}, {"x": 24.5, "mass": 1}, {"x": x, "mass": 1}]
    rejects(carbody(point_masses=masses),
            r"^carbody\.point_masses\[2\]\.x: must be within \[0, 24\.5\] \(carbody\.length\)")


def test_point_mass_x_uses_the_configured_length():
    config = parse_config(carbody(length=30, point_masses=[{"x": 30.0, "mass": 1}]))
    assert config.carbody.point_masses[0].x == 30.0


@pytest.mark.parametrize("xs", [[0, 5, 5], [0, 5, 3]])
def test_section_x_strictly_increasing(xs):
    rejects(beam(sections=[{"x": x} for x in xs]),
            r"^carbody\.beam\.sections\[2\]\.x: must be greater than the previous station's x "
            r"\(5\.0\), got ")


def test_point_mass_errors_name_the_list_index():
    masses = [{"x": 0, "mass": 1}, {"x": 1, "mass": 2}, {"x": 2, "mass": -3}]
    rejects(carbody(point_masses=masses),
            r"^carbody\.point_masses\[2\]\.mass: must be > 0, got -3$")


@pytest.mark.parametrize(("data", "pattern"), [
    (carbody(point_masses=[{"x": 1}]),
     r"^carbody\.point_masses\[0\]\.mass: required key is missing, got \{'x': 1\}$"),
    (carbody(point_masses=[{"mass": 1}]), r"^carbody\.point_masses\[0\]\.x: required key"),
    (beam(sections=[{"GJ": 1}]), r"^carbody\.beam\.sections\[0\]\.x: required key is missing"),
])
def test_required_keys(data, pattern):
    rejects(data, pattern)


def test_long_values_are_shortened_in_messages():
    message = rejects(carbody(beam="x" * 500), r"^carbody\.beam: must be a mapping, got 'x")
    assert len(message) < 120


# ------------------------------------------------------------------ files
def one_line_error(path, pattern):
    with pytest.raises(ConfigError, match=pattern) as info:
        load_config(path)
    assert "\n" not in str(info.value)
    assert info.value.__cause__ is None
    return str(info.value)


def test_missing_file(tmp_path):
    path = tmp_path / "x.yaml"
    assert one_line_error(path, "config file not found") == f"config file not found: '{path}'"


def test_missing_file_named_like_a_builtin_body():
    one_line_error("khadanga_beam", r"config file not found: 'khadanga_beam'; 'khadanga_beam' is a "
                                   r"built-in body, use builtin_config")


def test_directory(tmp_path):
    one_line_error(tmp_path,
                   rf"config path is a directory, not a file: '{re.escape(str(tmp_path))}'")


def test_nul_byte_in_path():
    one_line_error("a\0b.yaml", r"cannot read config file")


@pytest.mark.parametrize("text", ["", "\n\n", "# only a comment\n# and another\n", "---\n"])
def test_empty_file(tmp_path, text):
    path = write(tmp_path, text)
    message = one_line_error(path, "the file is empty")
    assert message == f"{path}: the file is empty; expected a mapping with keys carbody, analysis"


@pytest.mark.parametrize(("text", "pattern"), [
    ("carbody:\n  length: 3\n   beam: 4\n",
     r"YAML syntax error at line 3, column 8: mapping values are not allowed here$"),
    ("carbody: [1, 2\n", r"YAML syntax error at line 2, column 1: "),
    ("a: 1\n---\nb: 2\n", r"YAML syntax error at line 2, column 1: "),
    ("carbody: !!python/object:os.system {}\n", r"YAML syntax error at line 1, column 10: "),
    ("carbody: \x00\n", r"YAML syntax error: unacceptable character"),
])
def test_yaml_syntax_errors(tmp_path, text, pattern):
    path = write(tmp_path, text)
    one_line_error(path, "^" + re.escape(str(path)) + ": " + pattern)


@pytest.mark.parametrize(("text", "shown"), [("- 1\n- 2\n", r"\[1, 2\]"), ("42\n", "42"),
                                             ("just text\n", "'just text'")])
def test_top_level_not_a_mapping(tmp_path, text, shown):
    path = write(tmp_path, text)
    one_line_error(path, "^" + re.escape(str(path)) + r": the top level must be a mapping with "
                   r"keys carbody, analysis, got " + shown + "$")


def test_parse_config_top_level_names_the_source():
    with pytest.raises(ConfigError, match=r"^<string>: the top level must be a mapping"):
        parse_config(None)


def test_non_utf8_file(tmp_path):
    path = tmp_path / "latin1.yaml"
    path.write_bytes("carbody:\n  model: b\xe9am\n".encode("latin-1"))
    one_line_error(path, r": not UTF-8 text \(byte 0xe9 at offset 19\)$")


def test_utf8_with_byte_order_mark(tmp_path):
    path = tmp_path / "bom.yaml"
    path.write_bytes(b"\xef\xbb\xbfanalysis:\n  n_modes: 5\n")
    assert load_config(path).analysis.n_modes == 5


def test_validation_error_in_file_names_the_key(tmp_path):
    path = write(tmp_path, "carbody:\n  beam:\n    EI_vertical: -1\n")
    one_line_error(path, r"^carbody\.beam\.EI_vertical: must be > 0, got -1$")


# ------------------------------------------------------------------ docs/config.md
DOC = Path(__file__).resolve().parent.parent / "docs" / "config.md"


def test_yaml_examples_in_the_docs_are_valid():
    blocks = re.findall(r"```yaml\n(.*?)```", DOC.read_text(encoding="utf-8"), flags=re.S)
    assert len(blocks) == 2
    full, minimal = (parse_config(yaml.safe_load(b)) for b in blocks)
    assert full.carbody.beam.theory == "timoshenko"
    assert len(full.carbody.beam.sections) == 4
    assert len(full.carbody.point_masses) == 3
    assert minimal == parse_config({"carbody": {"beam": {"elements": 40}},
                                    "analysis": {"n_modes": 8}})


def test_docs_list_every_key():
    text = DOC.read_text(encoding="utf-8")
    from studies.config.reduction import (
        DampingBandConfig,
        DampingConfig,
        PointConfig,
        ReductionConfig,
    )

    classes = (CarbodyConfig, BeamConfig, PointMass, SectionStation, ReductionConfig,
               DampingConfig, DampingBandConfig, PointConfig)
    keys = {f.name for cls in classes for f in dataclasses.fields(cls)} | {"n_modes"}
    missing = sorted(k for k in keys if f"`{k}`" not in text)
    assert not missing, f"keys not documented in docs/config.md: {missing}"
