"""Monitor nodes of a transient run: which nodes the ``[simulation.monitor]`` table names.

Separate from :mod:`.build` (which imports the FE model and the compiled bit laws) so that
``drillstring check`` validates the monitor table without importing numba.
"""
from __future__ import annotations

import numpy as np

from ..errors import CaseError
from ..mesh import build_mesh

__all__ = ["mesh_of", "monitor_nodes"]


def mesh_of(case):
    try:
        return build_mesh(case)
    except CaseError:
        raise
    except Exception as exc:  # pragma: no cover - a mesh failure is a foundation bug
        raise CaseError("mesh", str(exc), "the mesh could not be built") from exc


def monitor_nodes(mesh, spec) -> tuple[np.ndarray, list[str]]:
    """Monitor node indices (sorted, unique) and a label for each."""
    nodes: dict[int, str] = {}
    for k, n in enumerate(spec.monitor.nodes):
        if not 0 <= n < mesh.n_nodes:
            raise CaseError(f"simulation.monitor.nodes[{k}]", n, f"a node number 0–{mesh.n_nodes - 1}")
        nodes.setdefault(int(n), f"node {n}")
    for k, md in enumerate(spec.monitor.md):
        try:
            n = mesh.node_at(md)
        except CaseError:
            raise CaseError(f"simulation.monitor.md[{k}]", md,
                            f"an MD on the string, {mesh.node_md[0]:g}–{mesh.node_md[-1]:g} m") from None
        nodes.setdefault(n, f"MD {md:g} m")
    if spec.monitor.stabilizers:
        for n in mesh.stabilizer_nodes:
            nodes.setdefault(int(n), "stabilizer")
    if not nodes:   # always something to look at: five nodes spread along the string
        for n in np.unique(np.linspace(1, mesh.n_nodes - 2, 5).astype(int)):
            nodes[int(n)] = f"node {n}"
    idx = np.array(sorted(nodes), dtype=int)
    return idx, [nodes[i] for i in idx]
