"""Post-processing: analyses of finished runs and of sweeps of static states (steering force, build tendency, collisions, ...)."""
