"""Shared constants for the FE tests: the 5 in × 4.276 in drill pipe of validation §2–4."""
OD, ID = 0.127, 0.108610
E_STEEL, G_STEEL, RHO_STEEL = 207e9, 79.3e9, 7850.0
