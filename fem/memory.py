"""Memory of a free-free shell solve, estimated from its DOF count before anything is assembled.

The peak resident memory of assembling K and M and computing the lowest modes grows linearly
with the number of DOF, at a rate that depends on the factorisation of ``K - shift M``; the
rates below are measured peaks (``ru_maxrss``) of whole solves of the built-in shell bodies with
30 elastic modes, fitted per solver, plus the Lanczos basis of ARPACK (``2 n_modes + 1``
vectors). ``benchmarks/shell_vs_calculix.py`` prints this estimate beside the measured peak;
docs/validation.md has the table.
"""

import os

__all__ = ["SolveMemoryError", "available_memory", "check_solve_memory", "largest_solve",
           "solve_memory"]

# (fixed bytes, bytes per DOF, growth) of the peak with 30 elastic modes, fitted to the peaks of
# the 24.5 x 3 x 3 m tube's solves (benchmarks/shell_vs_calculix.py); the bytes per DOF grow
# as (n_dof / 2e5) ** growth above 2e5 DOF. Nested dissection keeps the factor of a shell
# linear in n_dof here; SuperLU's minimum degree fills faster: 3 666 MiB at 398 868 DOF of the
# framed default body, 8.7-10.6 GB at 1 011 372 DOF of the tube (an over-estimate there).
PEAK = {
    "pardiso": (75e6, 4650.0, 0.0),  # 301, 4 448, 9 044 MiB at 51 852, 1 011 372, 2 020 800 DOF
    "cholmod": (105e6, 3950.0, 0.0),  # 297, 860, 1 615 MiB at 51 852, 207 372, 402 348 DOF
    "superlu": (45e6, 6250.0, 0.5),  # 352, 1 279 MiB at 51 852, 207 372 DOF
}
_GROWTH_FROM = 2e5
_MEASURED_MODES = 30


class SolveMemoryError(MemoryError):
    """A free-free solve that would need more memory than the machine has available.

    Attributes
    ----------
    n_dof : int
    need, available : float, bytes
    solver : str
    """

    def __init__(self, n_dof, need, available, solver):
        self.n_dof, self.need, self.available, self.solver = n_dof, need, available, solver
        super().__init__(
            f"the free-free solve of {n_dof} DOF needs about {need / 1e9:.1f} GB with "
            f"{solver}, this machine has {available / 1e9:.1f} GB available")


def solve_memory(n_dof, solver, n_modes=_MEASURED_MODES):
    """Estimated peak resident memory (bytes) of assembling and solving a shell model.

    Parameters
    ----------
    n_dof : int
    solver : {"pardiso", "cholmod", "superlu"}
        The factorisation (see :func:`fem.eigen.available_solver`).
    n_modes : int
        Elastic modes computed.

    Returns
    -------
    float, bytes
    """
    if solver not in PEAK:
        raise ValueError(f"solver must be one of {tuple(PEAK)}, got {solver!r}")
    fixed, per_dof, growth = PEAK[solver]
    per_dof *= max(1.0, n_dof / _GROWTH_FROM) ** growth
    lanczos = 8.0 * 2 * (n_modes - _MEASURED_MODES)  # ARPACK's ncv = 2 n_modes + 1 vectors
    return fixed + n_dof * (per_dof + lanczos)


def largest_solve(available, solver, n_modes=_MEASURED_MODES):
    """The largest DOF count whose estimated solve fits in ``available`` bytes."""
    low, high = 0, 1
    while solve_memory(high, solver, n_modes) <= available:
        low, high = high, 2 * high
    while high - low > 1:  # the estimate grows with n_dof: bisect
        middle = (low + high) // 2
        low, high = (middle, high) if solve_memory(middle, solver, n_modes) <= available else (
            low, middle)
    return low


def available_memory():
    """Memory the machine can give a new process now (bytes), or None where unknown.

    Linux's ``MemAvailable`` (free memory plus the caches it can drop), else the physical
    memory from ``os.sysconf``.
    """
    try:
        with open("/proc/meminfo") as f:
            info = dict(line.split(":", 1) for line in f if ":" in line)
        return int(info["MemAvailable"].split()[0]) * 1024
    except (OSError, KeyError, ValueError):
        pass
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):
        return None


def check_solve_memory(n_dof, solver, n_modes=_MEASURED_MODES, available=None):
    """Refuse a solve whose estimated peak exceeds the memory available.

    Parameters
    ----------
    n_dof : int
    solver : {"pardiso", "cholmod", "superlu"}
    n_modes : int
    available : float, bytes, optional
        Default: :func:`available_memory` (no check where that is unknown).

    Returns
    -------
    float, bytes
        The estimate.

    Raises
    ------
    SolveMemoryError
    """
    need = solve_memory(n_dof, solver, n_modes)
    if available is None:
        available = available_memory()
    if available is not None and need > available:
        raise SolveMemoryError(n_dof, need, available, solver)
    return need
