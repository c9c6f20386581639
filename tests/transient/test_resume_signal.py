"""A run stopped by SIGTERM between two regular checkpoints and resumed from the checkpoint the
signal wrote repeats the uninterrupted run bit for bit (the modified-Newton cache travels in
that checkpoint), on the solver's Python path and in compiled batches."""
from __future__ import annotations

import os
import signal

import numpy as np
import pytest
import scipy.sparse as sp
import xarray as xr

from drillstring.integrators.linalg import BlockTridiagonal, Factorization
from drillstring.transient import run as run_mod
from drillstring.transient import run_transient
from drillstring.transient.fused import BatchStepper
from drillstring.transient.observe import Observer
from drillstring.transient.output import load_checkpoint
from drillstring.transient.resume import RunInterrupted

from transient_cases import short_well

# rate-independent bit (the compiled batches cover it); dt 1.5 ms: 0.09 s = 60 steps,
# regular checkpoints every 0.03 s = 20 steps; the signal lands at step 27 (mid-interval)
SIM = {"run": "drilling", "duration": "0.09 s", "bit": {"law": "rate_independent"}, "unbalance": "2 mm",
       "monitor": {"md": [120, 250, 400]}, "output": {"checkpoint_interval": "0.03 s", "snapshot_interval": "0.015 s",
                                                        "flush_every": 8}}
K_CK = 20
SIGNAL_STEP = 27


class _Kill(Observer):
    """Sends SIGTERM to this process when it sees step ``at`` (as `kill` from outside would)."""
    name = "kill"

    def __init__(self, at):
        self.at = at

    def step(self, s, writer):
        if s.k == self.at:
            os.kill(os.getpid(), signal.SIGTERM)


def _small_batches(prep, dt):
    # batches of 4 steps: a batch then ends between two checkpoints as the Python path's step does
    return BatchStepper(prep, dt, size=4)


@pytest.mark.parametrize("batches", [False, True])
def test_signal_mid_interval_resumes_bit_for_bit(tmp_path, monkeypatch, batches):
    if batches:
        monkeypatch.setattr(run_mod, "batch_stepper", _small_batches)
    full = run_transient(short_well(SIM), tmp_path / "full.nc", batches=batches)
    part = tmp_path / "part.nc"
    with pytest.raises(RunInterrupted):
        run_transient(short_well(SIM), part, batches=batches, observers=[_Kill(SIGNAL_STEP)])
    k = int(load_checkpoint(part)["step"])
    assert k % K_CK != 0 and k >= SIGNAL_STEP     # the signal's own checkpoint, mid-interval
    run_transient(short_well(SIM), part, resume=True, batches=batches)
    with xr.open_dataset(full) as a, xr.open_dataset(part) as b:
        assert b.attrs["complete"] == 1
        assert set(a.data_vars) == set(b.data_vars) and a.sizes == b.sizes
        for name in a.data_vars:
            # the same iterations from the same factorization: equal to the last bit
            np.testing.assert_array_equal(b[name].values, a[name].values, err_msg=name)


def _matrix(n_blocks=5, k=6, seed=3):
    rng = np.random.default_rng(seed)
    D = rng.standard_normal((n_blocks, k, k)) + 8.0 * np.eye(k)
    L, U = rng.standard_normal((n_blocks - 1, k, k)), rng.standard_normal((n_blocks - 1, k, k))
    return BlockTridiagonal(D, L, U, np.arange(n_blocks * k))


@pytest.mark.parametrize("kind", ["block", "dense", "sparse"])
def test_factorization_round_trip_solves_identically(kind):
    A = _matrix()
    A = {"block": A, "dense": A.tocsc().toarray(), "sparse": A.tocsc()}[kind]
    f = Factorization(A, tag=1.5e-3)
    g = Factorization.from_arrays(f.to_arrays())
    assert g._kind == f._kind == kind and g.tag == f.tag
    b = np.linspace(-1.0, 2.0, 30)
    np.testing.assert_array_equal(g.solve(b), f.solve(b))
    ref = np.linalg.solve(A.toarray() if sp.issparse(A) else (A if kind == "dense" else A.tocsc().toarray()), b)
    np.testing.assert_allclose(g.solve(b), ref, rtol=1e-10)   # a solve, not just equal garbage
