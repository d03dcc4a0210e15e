"""A seeded fuzz of the configuration loader: any mapping gives a Config or a ConfigError.

Hypothesis edits the built-in configurations: it replaces the value at a random key path by
a random value (numbers, including NaN, infinities and extremes, text, lists, mappings,
None, booleans), deletes keys and adds unknown ones, and writes random YAML text. Whatever
comes out, :func:`studies.config.parse_config` and :func:`studies.config.load_config` must
either return a configuration or raise :class:`ConfigError` (one line), never anything else.
The run is derandomised (the same examples on every machine) and bounded: 300 edits and 100
texts, each parse a few milliseconds.
"""

import json

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from studies.config import ConfigError, builtin_config, config_to_dict, load_config, parse_config

FUZZ = {"derandomize": True, "deadline": None, "database": None,
        "suppress_health_check": [HealthCheck.too_slow, HealthCheck.function_scoped_fixture]}
BASES = {name: config_to_dict(builtin_config(name))
         for name in ("wang2022", "wang2022_shell", "khadanga")}

scalars = st.one_of(
    st.none(), st.booleans(), st.integers(min_value=-10**12, max_value=10**12),
    st.floats(allow_nan=True, allow_infinity=True), st.sampled_from([0, -1, 1e-300, 1e300]),
    st.text(max_size=12), st.sampled_from(["shell", "mesh", "deck", "fe", "plates", "both"]))
values = st.recursive(scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=8), inner, max_size=4)),
    max_leaves=8)


def key_paths(data, prefix=()):
    """Every key path of nested mappings and lists."""
    if isinstance(data, dict):
        for k, v in data.items():
            yield (*prefix, k)
            yield from key_paths(v, (*prefix, k))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield (*prefix, i)
            yield from key_paths(v, (*prefix, i))


PATHS = {name: list(key_paths(data)) for name, data in BASES.items()}


def one_line(read, source):
    """``read(source)`` returns, or raises a one-line ConfigError (anything else propagates)."""
    try:
        read(source)
    except ConfigError as e:
        return "\n" not in str(e)
    return True


@st.composite
def edited_configs(draw):
    name = draw(st.sampled_from(sorted(BASES)))
    data = json.loads(json.dumps(BASES[name]))
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(PATHS[name]))
        parent = data
        try:
            for k in path[:-1]:
                parent = parent[k]
            action = draw(st.sampled_from(["replace", "delete", "add"]))
            if action == "replace":
                parent[path[-1]] = draw(values)
            elif action == "delete" and isinstance(parent, dict):
                parent.pop(path[-1], None)
            elif isinstance(parent, dict):
                parent[draw(st.text(min_size=1, max_size=8))] = draw(values)
        except (KeyError, IndexError, TypeError):  # an earlier edit changed the structure
            continue
    return data


@settings(max_examples=300, **FUZZ)
@given(edited_configs())
@pytest.mark.filterwarnings("ignore")
def test_an_edited_configuration_parses_or_is_a_config_error(data):
    assert one_line(parse_config, data)


@settings(max_examples=100, **FUZZ)
@given(st.one_of(st.text(max_size=200), st.builds(yaml.safe_dump, edited_configs())))
def test_any_text_loads_or_is_a_config_error(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("fuzz") / "c.yaml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    assert one_line(load_config, path)
