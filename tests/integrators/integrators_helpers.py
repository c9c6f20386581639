"""Small reference problems for the integrator tests (no drilling in here)."""
import numpy as np
import scipy.sparse as sp


def chain(n: int, k: float = 1.0e4, m: float = 2.0, lumped: bool = True):
    """Fixed-free chain of n springs k (N/m) and masses m (kg): tridiagonal sparse K and M.

    Closed-form frequencies: omega_j = 2 sqrt(k/m) sin((2j - 1) pi / (2 (2n + 1))), j = 1..n
    (lumped mass). ``lumped=False`` gives a consistent (bar-element) mass of the same total.
    """
    main = np.full(n, 2.0 * k)
    main[-1] = k
    K = sp.diags([np.full(n - 1, -k), main, np.full(n - 1, -k)], [-1, 0, 1], format="csc")
    if lumped:
        M = sp.diags(np.full(n, m), format="csc")
    else:
        d = np.full(n, 4.0 * m / 6.0)
        d[-1] = 2.0 * m / 6.0
        M = sp.diags([np.full(n - 1, m / 6.0), d, np.full(n - 1, m / 6.0)], [-1, 0, 1], format="csc")
    return K, M


def chain_frequencies(n: int, k: float = 1.0e4, m: float = 2.0) -> np.ndarray:
    j = np.arange(1, n + 1)
    return 2.0 * np.sqrt(k / m) * np.sin((2 * j - 1) * np.pi / (2 * (2 * n + 1)))
