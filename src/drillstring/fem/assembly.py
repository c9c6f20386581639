"""Sparse assembly over the free DOFs, vectorized over elements and nodes.

The sparsity pattern of a chain of 2-node elements is fixed (banded, half-bandwidth 11 in the
MD ordering of the nodes), so it is built once: every element entry (ne×144) and every nodal
block entry (nn×36) gets the index of its slot in the CSR data array of the *reduced* matrix
(fixed DOFs removed; entries that touch a fixed DOF go to a trash slot). Assembling is then
one ``np.bincount`` over the stacked blocks; no Python loop over elements.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

NDOF = 6


class Assembler:
    """Scatter maps from element (12×12) and node (6×6) blocks to reduced CSR matrices.

    Parameters
    ----------
    n_nodes: number of nodes (element e joins nodes e and e+1).
    free: boolean mask (n_nodes*6,) of the DOFs kept as unknowns.
    """

    def __init__(self, n_nodes: int, free: np.ndarray):
        self.n_nodes = n_nodes
        self.n_full = n_nodes * NDOF
        self.free = np.asarray(free, bool)
        self.n = int(self.free.sum())
        red = -np.ones(self.n_full, dtype=np.int64)
        red[self.free] = np.arange(self.n)
        self.reduced_index = red
        ne = n_nodes - 1
        edofs = (np.arange(ne)[:, None] * NDOF + np.arange(12)[None, :])          # (ne,12)
        ndofs = (np.arange(n_nodes)[:, None] * NDOF + np.arange(NDOF)[None, :])   # (nn,6)
        self.elem_dofs = edofs
        self.node_dofs = ndofs
        er = red[edofs][:, :, None].repeat(12, 2)
        ec = red[edofs][:, None, :].repeat(12, 1)
        nr = red[ndofs][:, :, None].repeat(NDOF, 2)
        nc = red[ndofs][:, None, :].repeat(NDOF, 1)
        rows = np.concatenate([er.ravel(), nr.ravel()])
        cols = np.concatenate([ec.ravel(), nc.ravel()])
        ok = (rows >= 0) & (cols >= 0)
        key = rows[ok] * self.n + cols[ok]
        ukey, inv = np.unique(key, return_inverse=True)
        self.indptr = np.searchsorted(ukey // self.n, np.arange(self.n + 1)).astype(np.int32)
        self.indices = (ukey % self.n).astype(np.int32)
        self.nnz = ukey.size
        slot = np.full(rows.size, self.nnz, dtype=np.int64)   # trash slot for fixed DOFs
        slot[ok] = inv
        self._elem_slot = slot[: er.size]
        self._node_slot = slot[er.size:]

    @property
    def elem_slots(self) -> np.ndarray:
        """Slot in the CSR data (length nnz+1, last = trash) of every element-block entry (ne*144,)."""
        return self._elem_slot

    @property
    def node_slots(self) -> np.ndarray:
        """Slot of every node-block entry (nn*36,)."""
        return self._node_slot

    def matrix(self, elem_blocks=None, node_blocks=None) -> sp.csr_matrix:
        """Reduced CSR matrix from (ne,12,12) element and/or (nn,6,6) node blocks."""
        data = self.data(elem_blocks, node_blocks)
        return self.csr(data)

    def data(self, elem_blocks=None, node_blocks=None) -> np.ndarray:
        """The CSR data vector (nnz,) only, for fast sums of pre-assembled parts."""
        out = np.zeros(self.nnz + 1)
        if elem_blocks is not None:
            out += np.bincount(self._elem_slot, weights=elem_blocks.ravel(), minlength=self.nnz + 1)
        if node_blocks is not None:
            out += np.bincount(self._node_slot, weights=node_blocks.ravel(), minlength=self.nnz + 1)
        return out[: self.nnz]

    def csr(self, data: np.ndarray) -> sp.csr_matrix:
        return sp.csr_matrix((data, self.indices, self.indptr), shape=(self.n, self.n))

    def elem_vector(self, fe: np.ndarray) -> np.ndarray:
        """Full-length vector (n_full,) from element vectors (ne,12)."""
        return np.bincount(self.elem_dofs.ravel(), weights=fe.ravel(), minlength=self.n_full)

    def gather(self, x_full: np.ndarray) -> np.ndarray:
        """Element DOF values (ne,12) of a full vector."""
        return x_full[self.elem_dofs]

    def full_matrix(self, elem_blocks=None, node_blocks=None) -> sp.csr_matrix:
        """Unreduced (n_full × n_full) matrix, for reactions and post-processing."""
        rows, cols, vals = [], [], []
        if elem_blocks is not None:
            rows.append(np.repeat(self.elem_dofs, 12, axis=1).ravel())
            cols.append(np.tile(self.elem_dofs, (1, 12)).ravel())
            vals.append(elem_blocks.ravel())
        if node_blocks is not None:
            rows.append(np.repeat(self.node_dofs, NDOF, axis=1).ravel())
            cols.append(np.tile(self.node_dofs, (1, NDOF)).ravel())
            vals.append(node_blocks.ravel())
        return sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                             shape=(self.n_full, self.n_full)).tocsr()
