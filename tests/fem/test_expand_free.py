"""expand_free / reduce_forces over the runs of free DOFs against the plain indexed form."""
import numpy as np

from drillstring.fem.kernels import expand_free, free_runs, reduce_forces


def test_expand_free_sets_every_entry_as_the_indexed_form_does():
    rng = np.random.default_rng(5)
    nf = 60
    for trial in range(20):
        fixed = rng.choice(nf, size=int(rng.integers(0, 9)), replace=False)
        free = np.setdiff1d(np.arange(nf), fixed)
        pdof = np.sort(rng.choice(fixed, size=min(2, fixed.size), replace=False)) if fixed.size else fixed
        q, v, a = (rng.standard_normal(free.size) for _ in range(3))
        pq, pv = rng.standard_normal(pdof.size), rng.standard_normal(pdof.size)
        ref = [np.zeros(nf) for _ in range(3)]
        for k, i in enumerate(free):
            ref[0][i], ref[1][i], ref[2][i] = q[k], v[k], a[k]
        ref[0][pdof], ref[1][pdof] = pq, pv
        out = [np.full(nf, np.nan) for _ in range(3)]      # uninitialized memory: every entry must be set
        expand_free(q, v, a, free_runs(free), pdof.astype(np.int64), pq, pv, *out)
        for x, y in zip(out, ref):
            np.testing.assert_array_equal(x, y)
        f, fm, grav, loads = (rng.standard_normal(nf) for _ in range(4))
        r, ma = np.empty(free.size), np.empty(free.size)
        reduce_forces(f, fm, grav, loads, np.zeros((0, free.size)), np.zeros(0), free_runs(free), r, ma)
        np.testing.assert_array_equal(r, f[free] - grav[free] - loads[free])
        np.testing.assert_array_equal(ma, fm[free])
