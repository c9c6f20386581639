"""Compiled scatter kernels of the tangent assembly (fused: no (ne,12,12) temporaries).

``slots`` map every entry of an element (12×12) or node (6×6) block, in C order, to its place in
the reduced CSR data array (the trash slot nnz for entries on fixed DOFs), see
:class:`~drillstring.fem.assembly.Assembler`.
"""
from __future__ import annotations

from numba import njit


@njit(cache=True)
def scatter_scaled_outer(data, slots, B, s, g, a):
    """data[slot] += s_e B_e + g_e ⊗ a_e over elements (B (ne,12,12), s (ne,), g, a (ne,12))."""
    ne = B.shape[0]
    for e in range(ne):
        base = e * 144
        for i in range(12):
            gi = g[e, i]
            for j in range(12):
                data[slots[base + i * 12 + j]] += s[e] * B[e, i, j] + gi * a[e, j]


@njit(cache=True)
def scatter_scaled(data, slots, B, s):
    """data[slot] += s_e B_e over elements."""
    ne = B.shape[0]
    for e in range(ne):
        base = e * 144
        for i in range(12):
            for j in range(12):
                data[slots[base + i * 12 + j]] += s[e] * B[e, i, j]


@njit(cache=True)
def scatter_gyro(data, slots, G, spin, gv):
    """data[slot] += Ω_e G_e + (G_e v_e) ⊗ ∂Ω_e/∂v_e, with Ω_e = (θ̇x_a + θ̇x_b)/2."""
    ne = G.shape[0]
    for e in range(ne):
        base = e * 144
        for i in range(12):
            for j in range(12):
                data[slots[base + i * 12 + j]] += spin[e] * G[e, i, j]
            data[slots[base + i * 12 + 3]] += 0.5 * gv[e, i]
            data[slots[base + i * 12 + 9]] += 0.5 * gv[e, i]


@njit(cache=True)
def scatter_node_sub(data, slots, nodes, B, k0, k1, sign):
    """data[slot] += sign·B over the DOF sub-block [k0, k1) of the listed nodes (B (n, k, k))."""
    for m in range(nodes.shape[0]):
        base = nodes[m] * 36
        for i in range(k1 - k0):
            for j in range(k1 - k0):
                data[slots[base + (k0 + i) * 6 + (k0 + j)]] += sign * B[m, i, j]
