"""Newmark and HHT-alpha from the general scheme give the numbers of their own textbook formulas."""
import numpy as np
import pytest

from drillstring.integrators import GeneralizedAlpha, LinearProblem, integrate

M = np.diag([2.0, 1.0, 1.5])
K = np.array([[300.0, -100.0, 0.0], [-100.0, 250.0, -150.0], [0.0, -150.0, 150.0]])
C = 0.01 * K + 0.2 * M
F0 = np.array([1.0, -2.0, 0.5])
force = lambda t: F0 * (1.0 + 0.7 * t)        # linear in time: F(t_{n+1+a}) = weighted F, exact
q0 = np.array([0.01, -0.02, 0.03])
v0 = np.array([0.1, 0.0, -0.1])
DT, N = 0.01, 300


def newmark_chopra(beta, gamma):
    """Incremental Newmark with effective stiffness (Chopra, Dynamics of Structures, Table 5.4.2)."""
    h = DT
    u, v = q0.copy(), v0.copy()
    a = np.linalg.solve(M, force(0.0) - C @ v - K @ u)
    khat = K + gamma / (beta * h) * C + M / (beta * h * h)
    a1 = M / (beta * h) + gamma / beta * C
    a2 = M / (2 * beta) + h * (gamma / (2 * beta) - 1) * C
    out = [u.copy()]
    for i in range(N):
        dp = force((i + 1) * h) - force(i * h) + a1 @ v + a2 @ a
        du = np.linalg.solve(khat, dp)
        dv = gamma / (beta * h) * du - gamma / beta * v + h * (1 - gamma / (2 * beta)) * a
        da = du / (beta * h * h) - v / (beta * h) - a / (2 * beta)
        u, v, a = u + du, v + dv, a + da
        out.append(u.copy())
    return np.array(out)


def hht_hughes(alpha_h):
    """HHT-alpha as in Hughes (The Finite Element Method, 1987, sec. 9.3), alpha_h in [-1/3, 0],
    unknown a_{n+1}: M a1 + (1+a) C v1 - a C v0 + (1+a) K d1 - a K d0 = (1+a) F1 - a F0."""
    beta, gamma = (1 - alpha_h) ** 2 / 4, (1 - 2 * alpha_h) / 2
    h, al = DT, alpha_h
    d, v = q0.copy(), v0.copy()
    a = np.linalg.solve(M, force(0.0) - C @ v - K @ d)
    lhs = M + (1 + al) * gamma * h * C + (1 + al) * beta * h * h * K
    out = [d.copy()]
    for i in range(N):
        dp = d + h * v + h * h * (0.5 - beta) * a
        vp = v + (1 - gamma) * h * a
        rhs = ((1 + al) * force((i + 1) * h) - al * force(i * h)
               - (1 + al) * (C @ vp + K @ dp) + al * (C @ v + K @ d))
        a1 = np.linalg.solve(lhs, rhs)
        d, v, a = dp + beta * h * h * a1, vp + gamma * h * a1, a1
        out.append(d.copy())
    return np.array(out)


def ours(solver):
    sol = integrate(solver, LinearProblem(M, K, C, force), 0.0, N * DT, q0, v0, DT)
    return sol.q


# both sides are exact linear recurrences; 1e-9 relative to the motion's size is round-off plus
# the Newton tolerances (rtol 1e-8 on a vanishing second increment)
TOL = 1e-9 * np.max(np.abs(q0))


@pytest.mark.parametrize("beta,gamma", [(0.25, 0.5), (1.0 / 6.0, 0.5), (0.3025, 0.6)])
def test_newmark_matches_chopra(beta, gamma):
    np.testing.assert_allclose(ours(GeneralizedAlpha.newmark(beta, gamma)),
                               newmark_chopra(beta, gamma), rtol=0, atol=TOL)


@pytest.mark.parametrize("alpha", [0.05, 0.1, 1.0 / 3.0])
def test_hht_matches_hughes(alpha):
    np.testing.assert_allclose(ours(GeneralizedAlpha.hht(alpha)), hht_hughes(-alpha),
                               rtol=0, atol=TOL)
