"""Derivation toolchain for the PHANToM Premium 1.5A model (parameters, symbolic model, codegen)."""
