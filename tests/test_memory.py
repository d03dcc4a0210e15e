"""A shell solve too large for the machine is refused after meshing, before assembly."""

import dataclasses

import pytest

import fem.eigen
import fem.memory
from fem.memory import SolveMemoryError, check_solve_memory, largest_solve, solve_memory
from studies.cli import main
from studies.config import ConfigError, builtin_config
from studies.models.carbody import build_model


def test_the_estimate_grows_with_the_dof_and_the_lanczos_basis():
    for solver in ("pardiso", "cholmod", "superlu"):
        assert solve_memory(2_000_000, solver) > solve_memory(1_000_000, solver)
    # 20 more modes: 40 more ARPACK vectors of 8 bytes per DOF
    extra = solve_memory(10**6, "pardiso", n_modes=50) - solve_memory(10**6, "pardiso")
    assert extra == pytest.approx(40 * 8 * 10**6)
    # SuperLU's factor fills more than a nested-dissection Cholesky
    assert solve_memory(10**6, "superlu") > solve_memory(10**6, "pardiso")


def test_largest_solve_inverts_the_estimate():
    n = largest_solve(8e9, "pardiso")
    assert solve_memory(n, "pardiso") <= 8e9 < solve_memory(n + 1, "pardiso")


def test_a_solve_that_does_not_fit_is_refused_with_the_numbers():
    with pytest.raises(SolveMemoryError, match=r"1000000 DOF needs about 4\.\d GB with "
                                               r"pardiso, this machine has 1\.0 GB available"):
        check_solve_memory(10**6, "pardiso", available=1e9)
    assert check_solve_memory(10**4, "pardiso", available=1e9) < 1e9


@pytest.fixture
def small_machine(monkeypatch):
    """A machine with 200 MB available; assembling anything would be a failure of the check."""
    monkeypatch.setattr(fem.memory, "available_memory", lambda: 200e6)

    def no_assembly(*args, **kwargs):
        raise AssertionError("the model was assembled before the memory check")

    monkeypatch.setattr("fem.shell.shell_model", no_assembly)


def fine_shell_config(element_size=0.05):
    config = builtin_config("wang2022_shell")
    shell = dataclasses.replace(config.carbody.shell, element_size=element_size)
    return dataclasses.replace(config, carbody=dataclasses.replace(config.carbody, shell=shell))


def test_build_model_names_the_key_the_value_and_what_fits(small_machine):
    config = fine_shell_config()
    with pytest.raises(ConfigError) as refused:
        build_model(config)
    message = str(refused.value)
    assert message.startswith("carbody.shell.element_size: the free-free solve of ")
    assert "this machine has 0.2 GB available; allowed here: at least " in message
    assert message.endswith("got 0.05")
    allowed = float(message.split("at least ")[1].split(" m")[0])
    n_dof = int(message.split("solve of ")[1].split(" DOF")[0])
    fits = largest_solve(200e6, fem.eigen.available_solver(), config.analysis.n_modes)
    # DOF scale as 1 / element_size^2; the allowed size is rounded up to three digits
    assert fits * 0.99 <= n_dof * (0.05 / allowed) ** 2 <= fits


def test_the_command_line_reports_the_refusal_in_one_line(small_machine, tmp_path, capsys):
    config = tmp_path / "fine.yaml"
    config.write_text("carbody:\n  model: shell\n  shell:\n    element_size: 0.05\n")
    assert main(["modes", str(config)]) == 2
    err = capsys.readouterr().err
    assert "carbody.shell.element_size: the free-free solve of" in err
    assert "Traceback" not in err
