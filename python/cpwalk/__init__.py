"""cpwalk: Python helpers for the cpwalk capture-point walking controller (plotting of run logs)."""
