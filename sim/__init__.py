"""Closed-loop software-in-the-loop simulation of the PHANToM Premium 1.5A with the ph15 runtime.

``sim.scenario`` (what a run is), ``sim.engine`` (the C and Python closed loops over
``libph15sim.so``), ``sim.log`` (the per-tick record and its files).
"""
