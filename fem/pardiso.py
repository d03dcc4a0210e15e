"""MKL PARDISO's sparse Cholesky factorisation, called through ctypes.

The ``mkl`` wheel (Intel Simplified Software License) ships the runtime library
``libmkl_rt`` and nothing to call it from Python; this module is that call, with the parameters
chosen for the symmetric positive definite ``K - sigma M`` of a shell body:

- ``mtype = 2``: real symmetric positive definite, the upper triangle in CSR, zero-based
  (``iparm[34] = 1``), so the arrays are passed as they are, once;
- ``iparm[1] = 3``: the parallel nested-dissection ordering of METIS. MKL's defaults are
  taken only when ``iparm[0] = 0``; with ``iparm[0] = 1`` every entry left at zero means its
  zero option, and ``iparm[1] = 0`` is minimum degree, which on a 400k-DOF shell body does
  2.9 times the floating-point operations of nested dissection (docs/validation.md);
- ``iparm[9] = 13``: pivots below ``1e-13`` of their scale would be perturbed (zero would
  mean ``10^0``), and a factorisation that perturbs any is refused;
- ``iparm[23] = 1``: the two-level parallel factorisation, whose one-vector solve is also 2
  times faster (400k DOF: 0.074 s instead of 0.145 s);
- a solve runs on as many threads as the factorisation did, whatever limit is set
  meanwhile (threadpoolctl's, for ARPACK): with fewer, the two-level factor gives wrong
  solutions;
- analysis, factorisation and solve are separate phases (11, 22, 33), so a solve neither
  re-checks nor re-converts the matrix.
"""

import ctypes
import ctypes.util
import glob
import os
import site
import sys
import weakref

import numpy as np
import scipy.sparse as sp

_ERRORS = {
    -1: "input inconsistent",
    -2: "not enough memory",
    -3: "reordering problem",
    -4: "zero or negative pivot: the matrix is not positive definite",
    -5: "unclassified (internal) error",
    -6: "reordering failed",
    -7: "diagonal matrix is singular",
    -8: "32-bit integer overflow",
    -9: "not enough memory for the out-of-core solver",
    -10: "error opening out-of-core files",
    -11: "read/write error with out-of-core files",
    -12: "pardiso_64 called from 32-bit library",
}

_library = None


def mkl_runtime():
    """The MKL runtime library ``libmkl_rt``, loaded once; None when it is not installed.

    Looked for where the ``mkl`` wheel puts it (``<prefix>/lib``, ``<user base>/lib`` or
    ``Library/bin`` on Windows), then on the system's library path.
    """
    global _library
    if _library is not None:
        return _library or None
    candidates = []
    for base in (sys.prefix, site.USER_BASE):
        for pattern in ("lib/libmkl_rt.so*", "lib/libmkl_rt*.dylib", "Library/bin/mkl_rt*.dll"):
            candidates += sorted(glob.glob(os.path.join(base, pattern)), key=len)
    found = ctypes.util.find_library("mkl_rt")
    if found:
        candidates.append(found)
    for path in candidates:
        try:
            library = ctypes.CDLL(path)
            library.pardiso  # noqa: B018 - the symbol must be there
        except (OSError, AttributeError):
            continue
        _int_p = ctypes.POINTER(ctypes.c_int32)
        library.pardiso.argtypes = [
            ctypes.c_void_p, _int_p, _int_p, _int_p, _int_p, _int_p, ctypes.c_void_p,
            ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p, _int_p, ctypes.c_void_p, _int_p,
            ctypes.c_void_p, ctypes.c_void_p, _int_p,
        ]
        library.pardiso.restype = None
        _library = library
        return library
    _library = False
    return None


class PardisoCholesky:
    """Factor of a sparse symmetric positive definite matrix by MKL PARDISO.

    Parameters
    ----------
    A : (n, n) sparse
        Symmetric positive definite; only its upper triangle is read.

    Raises
    ------
    ImportError
        If the MKL runtime is not installed.
    numpy.linalg.LinAlgError
        If PARDISO fails, e.g. the matrix is not positive definite.

    Attributes
    ----------
    factor_nonzeros : int
        Nonzeros of the Cholesky factor.
    peak_memory : int, bytes
        PARDISO's own peak memory over analysis and factorisation.
    """

    def __init__(self, A):
        library = mkl_runtime()
        if library is None:
            raise ImportError("the MKL runtime (libmkl_rt) is not installed: pip install mkl")
        upper = sp.triu(sp.csr_array(A), format="csr")
        upper.sum_duplicates()
        upper.sort_indices()
        if upper.nnz >= 2**31:
            raise ValueError(f"{upper.nnz} nonzeros exceed PARDISO's 32-bit indices")
        self.n = upper.shape[0]
        self._pardiso = library.pardiso
        self._data = np.ascontiguousarray(upper.data, dtype=float)
        self._indptr = np.ascontiguousarray(upper.indptr, dtype=np.int32)
        self._indices = np.ascontiguousarray(upper.indices, dtype=np.int32)
        self._handle = np.zeros(64, dtype=np.int64)
        self._perm = np.zeros(self.n, dtype=np.int32)
        self._iparm = np.zeros(64, dtype=np.int32)
        self._iparm[[0, 1, 9, 17, 23, 34]] = (1, 3, 13, -1, 1, 1)
        self._threads = library.MKL_Get_Max_Threads()
        self._set_threads = library.MKL_Set_Num_Threads_Local
        self._phase(11, np.zeros(self.n))
        weakref.finalize(self, _release, self._pardiso, self._handle, self.n, self._iparm)
        self._phase(22, np.zeros(self.n))
        if self._iparm[13] != 0:
            raise np.linalg.LinAlgError(f"PARDISO perturbed {self._iparm[13]} pivots: the "
                                        "matrix is not positive definite")
        self.factor_nonzeros = int(self._iparm[17])
        self.peak_memory = 1024 * int(max(self._iparm[14], self._iparm[15] + self._iparm[16]))

    def _phase(self, phase, b):
        x = np.zeros_like(b)
        _call(self._pardiso, self._handle, phase, self.n, self._iparm,
              (self._data, self._indptr, self._indices, self._perm, b, x),
              1 if b.ndim == 1 else b.shape[1])
        return x

    def __call__(self, b):
        """Solve ``A x = b``.

        Parameters
        ----------
        b : (n,) or (n, k) float

        Returns
        -------
        x : same shape as b
        """
        b = np.asarray(b, dtype=float)
        if b.shape[0] != self.n:
            raise ValueError(f"b has {b.shape[0]} rows, the matrix {self.n}")
        b = np.ascontiguousarray(b) if b.ndim == 1 else np.asfortranarray(b)
        previous = self._set_threads(self._threads)
        try:
            return self._phase(33, b)
        finally:
            self._set_threads(previous)


def _call(pardiso, handle, phase, n, iparm, arrays=None, n_rhs=1):
    """One call of ``pardiso`` (real SPD, one matrix) for ``phase``; raise on its error.

    ``arrays``: the upper triangle's ``data, indptr, indices``, the permutation, ``b`` and
    ``x``; None where the phase reads none of them (-1, release).
    """
    pointers = [a.ctypes.data for a in arrays] if arrays else [None] * 6
    data, indptr, indices, perm, b, x = pointers
    error = ctypes.c_int32(0)
    pardiso(handle.ctypes.data, ctypes.byref(ctypes.c_int32(1)), ctypes.byref(ctypes.c_int32(1)),
            ctypes.byref(ctypes.c_int32(2)), ctypes.byref(ctypes.c_int32(phase)),
            ctypes.byref(ctypes.c_int32(n)), data, indptr, indices, perm,
            ctypes.byref(ctypes.c_int32(n_rhs)), iparm.ctypes.data,
            ctypes.byref(ctypes.c_int32(0)), b, x, ctypes.byref(error))
    if error.value != 0:
        reason = _ERRORS.get(error.value, "unknown error")
        raise np.linalg.LinAlgError(f"PARDISO phase {phase} failed: {reason} "
                                    f"(error {error.value})")


def _release(pardiso, handle, n, iparm):
    """Free PARDISO's memory of a factor (phase -1)."""
    _call(pardiso, handle, -1, n, iparm)
