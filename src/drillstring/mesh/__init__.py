"""Finite-element mesh of the string along the hole."""
from .mesh import Mesh, build_mesh, mesh_nodes

__all__ = ["Mesh", "build_mesh", "mesh_nodes"]
