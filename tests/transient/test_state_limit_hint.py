"""A state outside the hole names its likely cause (issue 17).

At 12 °/30 m on the whole Jinqian well, a reading-2 run started at rest let the vertical pipe
fall onto the kick-off: 230 kN of compression in 8.5 m elements, whose span Euler load
12 EI/L² is 92 kN. The discrete string has no stable shape there, snaps across the hole and a
node hits the wall 19 mm deep; the same run at dt/4 stops at the same place, with 2 m elements
it does not stop (examples/jinqian_511_7_h1/README.md). The error told the user to reduce dt;
it now says the mesh cannot hold the buckled string and which element length can.
"""
from __future__ import annotations

import numpy as np
import pytest

from drillstring.fem.stability import SPAN_EULER
from drillstring.transient.resume import StateLimitError, check_in_hole
from drillstring.transient.run import prepare

from transient_cases import short_well


@pytest.fixture(scope="module")
def prep():
    return prepare(short_well({"run": "off_bottom", "duration": "0.01 s", "unbalance": None}))


def _outside(prep, strain):
    """The static state with every element shortened by ``strain`` and one vertical node 20 mm
    into the wall (beyond the limit: 0.25 × the ~50 mm contact radius is ~13 mm)."""
    m = prep.model
    qf = m.expand(prep.q0)[0].copy()
    s = m.node_md - m.node_md[0]
    qf[0::6] -= strain * s                        # u (+ down-hole): a uniform shortening
    j = int(np.argmin(abs(m.node_md - 60.0)))     # in the vertical section
    k = list(m.contact_nodes).index(j)
    qf[6 * j + 1] = m.contact_clearance[k] + 0.02
    return qf, j


def test_compressed_beyond_the_span_euler_load_says_refine_the_mesh(prep):
    m = prep.model
    EA = m.sec.E * m.sec.A
    # a compression twice the drill pipe's span Euler load 12 EI/L²
    P = 2.0 * SPAN_EULER * float(np.min(m.sec.E * m.sec.I / m.L**2))
    qf, j = _outside(prep, P / float(np.min(EA)))
    with pytest.raises(StateLimitError) as e:
        check_in_hole(m, qf, 0.5, m.node_md)
    msg = str(e.value)
    assert e.value.node == j and "mm into the wall" in msg
    assert "12 EI/L^2" in msg and "mesh.zone" in msg and "smaller dt does not help" in msg


def test_no_compression_keeps_the_general_advice(prep):
    m = prep.model
    qf, j = _outside(prep, 0.0)
    with pytest.raises(StateLimitError) as e:
        check_in_hole(m, qf, 0.5, m.node_md)
    assert "Reduce simulation.dt" in str(e.value) and "12 EI/L^2" not in str(e.value)


def test_worst_excess_prefilter_gives_the_plain_hypot_answer():
    """The in-hole check skips hypot for nodes well inside: the same index as the plain test
    max over nodes of hypot(v, w) − clearance − limit, on states around the limit."""
    import numpy as np

    from drillstring.transient.resume import _worst_excess
    rng = np.random.default_rng(11)
    nn = 60
    idx = np.arange(1, nn, dtype=np.int64)
    clearance = rng.uniform(0.01, 0.03, idx.size)
    lim0 = 0.1 * rng.uniform(0.05, 0.1, idx.size)
    for trial in range(400):
        lim = lim0
        qf = np.zeros(6 * nn)
        r = (clearance + lim) * rng.uniform(0.9, 1.02 if trial % 2 else 0.999, idx.size)
        phi = rng.uniform(0, 2 * np.pi, idx.size)
        qf[6 * idx + 1], qf[6 * idx + 2] = r * np.cos(phi), r * np.sin(phi)
        if trial % 50 == 7:
            qf[6 * idx[3] + 2] = np.nan
        if trial % 50 == 9:           # a negative limit (the batch test's "every node beyond")
            lim = np.full_like(lim, -1.0)
        over = np.hypot(qf[6 * idx + 1], qf[6 * idx + 2]) - clearance - lim
        bad = ~(over <= 0.0)
        if np.any(bad & ~np.isfinite(over)):
            expect = int(np.nonzero(bad & ~np.isfinite(over))[0][0])
        elif bad.any():
            expect = int(np.nanargmax(np.where(bad, over, -np.inf)))
        else:
            expect = -1
        assert _worst_excess(qf, idx, clearance, lim) == expect
