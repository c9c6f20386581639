"""Results as tables: a result's :class:`xarray.Dataset` as a tidy :class:`pandas.DataFrame`.

A result Dataset holds variables over different dimensions (per node and per element, per
load case, per mode …); one DataFrame over all of them would be their Cartesian product. So
:func:`dataframe_of` returns the variables that share one set of dimensions, indexed by them:
by default the largest such table, or the one over ``dims``.
"""
from __future__ import annotations

import numpy as np

__all__ = ["dataframe_of", "tables_of"]


def tables_of(ds) -> dict[tuple[str, ...], list[str]]:
    """Data variables of ``ds`` grouped by their dimensions."""
    groups: dict[tuple[str, ...], list[str]] = {}
    for name, v in ds.data_vars.items():
        groups.setdefault(tuple(v.dims), []).append(name)
    return groups


def dataframe_of(ds, dims=None):
    """The variables of ``ds`` over ``dims`` (default: the largest group) as a DataFrame.

    Columns are the variable names (units in ``df.attrs["units"]``, a dict by column); the
    index is the dimensions' coordinates. Raises ``ValueError`` naming the groups when no
    variable has exactly ``dims``.
    """
    groups = tables_of(ds)
    if not groups:
        raise ValueError("the dataset has no data variables")
    if dims is None:
        key = max(groups, key=lambda d: (int(np.prod([ds.sizes[x] for x in d])) if d else 1, len(groups[d])))
    else:
        key = (dims,) if isinstance(dims, str) else tuple(dims)
        if key not in groups:
            raise ValueError(f"no variable over {key}; the tables are over {sorted(groups)}")
    if not key:
        import pandas as pd
        df = pd.DataFrame({n: [ds[n].values.item()] for n in groups[key]})
    else:
        df = ds[groups[key]].to_dataframe()
        df = df[[c for c in groups[key] if c in df.columns]]
    df.attrs["units"] = {n: ds[n].attrs.get("units", "") for n in groups[key]}
    return df
