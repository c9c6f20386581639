"""Writes :mod:`drillstring.fem._lanes`, the dynamic element pass as straight-line code over lanes.

    python -m drillstring.fem.lanes_gen      # rewrites src/drillstring/fem/_lanes.py

The element forces of a dynamic residual (the compact chord-frame law of
:func:`drillstring.fem.kernels.compact_element_data`: d = T q + d_mis, fc = (K₀ + P K_G) d +
(αM + βK₀) ḋ + Ω G ḋ, fa = M ä, both rotated back by Tᵀ) are the same few hundred operations
for every element. Written as sweeps over elements (one loop per matrix entry, (12, ne)
temporaries between them) they cost 5–6 passes over memory per entry; written out here, once,
as one loop body over the 8 elements ("lanes") of a chunk, every temporary stays in a register
and the compiler vectorizes across the lanes. The body keeps each sum's order and form of the
sweeps it replaces (same products, same accumulation order per row, signs as ±), so the forces
are the same to the last bit (tested: tests/fem/test_fast_kernels.py). A test also checks that
the committed module is this generator's output.

Element data per chunk: ``lanes`` (nch, NROW, 8), rows as in :data:`ROWS`; forces (nch, NOUT, 8):
rows 0–11 Tᵀ fc, 12–23 Tᵀ fa, 24 the axial force P.
"""
from __future__ import annotations

from pathlib import Path

# the compact data's layout (kernels.PLANE_Y, PLANE_Z, _SIGN_Z, _UPPER, _BARS; repeated here so
# that the generator runs without numba; tests/fem/test_fast_kernels.py checks they agree)
PLANE_Y = (1, 5, 7, 11)
PLANE_Z = (2, 4, 8, 10)
SIGN_Z = (1.0, -1.0, 1.0, -1.0)
UPPER = ((0, 1, 2, 3), (1, 4, 5, 6), (2, 5, 7, 8), (3, 6, 8, 9))
BARS = ((0, 6), (3, 9))

LANES = 8
# rows of an element's data: T's four 3×3 blocks (b, i, j), d_mis, EA/L, the fixed axial force,
# the plane's upper triangles of K₀, K_G, M, the bars' K₀ and M ((0,0), (0,1), (1,1) per bar), G
ROWS = {"T": (0, 36), "dmis": (36, 12), "EAL": (48, 1), "Pfix": (49, 1), "K": (50, 10), "KG": (60, 10),
        "M": (70, 10), "BK": (80, 6), "BM": (86, 6), "G": (92, 16)}
NROW = 108
NOUT = 25


def _body(ind):
    L = []
    a = L.append
    T, DM, EA, PF = ROWS["T"][0], ROWS["dmis"][0], ROWS["EAL"][0], ROWS["Pfix"][0]
    RK, RKG, RM, RBK, RBM, RG = (ROWS[k][0] for k in ("K", "KG", "M", "BK", "BM", "G"))

    def ld(row):
        return f"pk[c + {row * LANES}]"

    for k in range(36):
        a(f"t{k} = {ld(T + k)}")
    a("# chord-frame q (d), v (v), a (a): d = T x, block by block")
    for src, p in (("qf", "d"), ("vf", "v"), ("xa", "a")):
        for b in range(4):
            for i in range(3):
                r = 3 * b + i
                a(f"{p}{r} = t{9 * b + 3 * i} * {src}[o + {3 * b}] + t{9 * b + 3 * i + 1} * {src}[o + {3 * b + 1}] "
                  f"+ t{9 * b + 3 * i + 2} * {src}[o + {3 * b + 2}]")
    a("# axial force from the chord stretch (geo 1), fixed (geo 2) or none")
    a(f"Pe = {ld(EA)} * (d6 - d0) if geo == 1 else ({ld(PF)} if geo == 2 else 0.0)")
    for i in range(12):
        a(f"d{i} = d{i} + {ld(DM + i)}")
    a("spin = 0.5 * (vf[o + 3] + vf[o + 9])")
    a("# axial and torsion bars: c = K₀ d + (βK₀ + αM) ḋ, m = M ä")
    for bi, (i0, i1) in enumerate(BARS):
        a(f"k00, k01, k11 = {ld(RBK + 3 * bi)}, {ld(RBK + 3 * bi + 1)}, {ld(RBK + 3 * bi + 2)}")
        a(f"m00, m01, m11 = {ld(RBM + 3 * bi)}, {ld(RBM + 3 * bi + 1)}, {ld(RBM + 3 * bi + 2)}")
        a(f"c{i0} = 0.0 + (k00 * d{i0} + k01 * d{i1} + (ray_b * k00 + ray_a * m00) * v{i0} "
          f"+ (ray_b * k01 + ray_a * m01) * v{i1})")
        a(f"c{i1} = 0.0 + (k01 * d{i0} + k11 * d{i1} + (ray_b * k01 + ray_a * m01) * v{i0} "
          f"+ (ray_b * k11 + ray_a * m11) * v{i1})")
        a(f"m{i0} = 0.0 + (m00 * a{i0} + m01 * a{i1})")
        a(f"m{i1} = 0.0 + (m01 * a{i0} + m11 * a{i1})")
    for u in range(10):
        a(f"K{u}, G{u}, M{u} = {ld(RK + u)}, {ld(RKG + u)}, {ld(RM + u)}")
    a("# bending planes x–y and x–z (through S = diag(1, −1, 1, −1): signs as ±)")
    for pl in range(2):
        rows = PLANE_Y if pl == 0 else PLANE_Z
        for i in range(4):
            ri = rows[i]
            a(f"c{ri} = 0.0")
            a(f"m{ri} = 0.0")
            for j in range(4):
                cj = rows[j]
                op = "+" if (1.0 if pl == 0 else SIGN_Z[i] * SIGN_Z[j]) > 0 else "-"
                u = UPPER[i][j]
                a(f"c{ri} = c{ri} {op} ((K{u} + Pe * G{u}) * d{cj} + (ray_b * K{u} + ray_a * M{u}) * v{cj})")
                a(f"m{ri} = m{ri} {op} M{u} * a{cj}")
    a("# gyroscopic: G[PZ, PY] = blk, G[PY, PZ] = −blkᵀ, times the element's mean spin")
    for i in range(4):
        zi = PLANE_Z[i]
        for j in range(4):
            yj = PLANE_Y[j]
            a(f"g = spin * {ld(RG + 4 * i + j)}")
            a(f"c{zi} = c{zi} + g * v{yj}")
            a(f"c{yj} = c{yj} - g * v{zi}")
    a("# back to the node frames: Tᵀ c, Tᵀ m")
    for src, base in (("c", 0), ("m", 12)):
        for b in range(4):
            for i in range(3):
                a(f"out[w + {(base + 3 * b + i) * LANES}] = t{9 * b + i} * {src}{3 * b} + t{9 * b + 3 + i} * {src}{3 * b + 1} "
                  f"+ t{9 * b + 6 + i} * {src}{3 * b + 2}")
    a(f"out[w + {(NOUT - 1) * LANES}] = Pe")
    return "\n".join(ind + x for x in L)


def _chunk_loop(chunks, lanes):
    # flat indices from one base per array (c, w, o): LLVM merges the run-time checks of all rows
    # of an array into one (rows of 2-d views each get their own and exceed its limits)
    return f"""    for ch in {chunks}:
        for l in {lanes}:
            o = 6 * ({LANES} * ch + l)
            c = {NROW * LANES} * ch + l
            w = {NOUT * LANES} * ch + l
{_body(" " * 12)}
"""


def _indent(text, n):
    return "\n".join((" " * n + line) if line else line for line in text.split("\n"))


def source() -> str:
    """The text of :mod:`drillstring.fem._lanes`."""
    # a run-time lane count even for whole chunks: LLVM does not vectorize a loop of a constant
    # 8 trips that needs run-time checks (a "tiny trip count")
    loops = _chunk_loop(f"range((ne + {LANES - 1}) // {LANES})", f"range(min({LANES}, ne - {LANES} * ch))")
    head = f'''"""GENERATED by ``python -m drillstring.fem.lanes_gen`` (the compact element law written out over
lanes; see that module): do not edit by hand, edit the generator and rerun it."""
from __future__ import annotations

from numba import njit

from ._vectorize import wide_vectorization

NROW = {NROW}
NOUT = {NOUT}
LANES = {LANES}

with wide_vectorization():    # the loop over lanes is vectorized only with these limits (see _vectorize)
    @njit("void(float64[::1], float64[::1], float64[::1], int64, float64[::1], int64, float64, float64, "
          "float64[::1])", cache=True, fastmath={{"contract"}})
    def element_lanes(qf, vf, af, geo, pk, ne, ray_a, ray_b, out):
        """Element forces of ne elements into out ((nch, NOUT, LANES) flat) from full q, v, a (af
        empty: none, its rows are then garbage) and the element data pk ((nch, NROW, LANES) flat)."""
        xa = af if af.shape[0] > 0 else vf
'''
    return head + _indent(loops.rstrip("\n"), 4) + "\n"


TARGET = Path(__file__).with_name("_lanes.py")


def main() -> None:
    TARGET.write_text(source(), encoding="utf-8")


if __name__ == "__main__":
    main()
