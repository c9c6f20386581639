"""A stable content hash of a validated case: what names and checks a sweep's results.

The hash is taken over the case's validated content (SI values after unit conversion), not over
its file: ``"16 t"`` and ``156906.6 N`` give the same hash, comments and key order do not
matter, and a survey read from ``well.survey_file`` enters through its stations (MD, inclination,
azimuth), so editing the CSV changes the hash while moving it does not.

Canonical form: ``case.model_dump(mode="json", by_alias=True)`` with the survey file replaced by
its stations and what changes no result left out: the ``sweep`` table (thresholds of an
operating-window map), ``display_units`` (how tables and figures are shown) and ``description``, written as JSON with sorted keys and no whitespace; floats are written by
``repr`` (shortest round-trip form), so equal floats give equal text. SHA-256 of its UTF-8 bytes.

The open tables (``simulation``, ``lumped``, ``torsion``) are hashed as written in the case (they
are validated later by their own models): ``duration = "2 s"`` and ``duration = 2.0`` hash
differently although they run the same.
"""
from __future__ import annotations

import hashlib
import json

__all__ = ["case_hash", "canonical_content", "HASH_EXCLUDED"]

#: Top-level tables that do not change any result and stay out of the hash.
HASH_EXCLUDED = ("sweep", "display_units", "description")


def canonical_content(case) -> dict:
    """The validated content of ``case`` as plain JSON types (what :func:`case_hash` hashes)."""
    data = case.model_dump(mode="json", by_alias=True)
    for key in HASH_EXCLUDED:
        data.pop(key, None)
    well = data.get("well", {})
    if well.get("survey_file") is not None:
        traj = case.trajectory()
        well["survey_file"] = {"md": [float(x) for x in traj.md], "inc": [float(x) for x in traj.inc],
                               "azi": [float(x) for x in traj.azi]}
    return data


def case_hash(case) -> str:
    """SHA-256 (hex, 64 characters) of the case's canonical content."""
    text = json.dumps(canonical_content(case), sort_keys=True, separators=(",", ":"), allow_nan=True)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()
