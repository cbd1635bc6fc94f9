"""ph15rt: Python binding of the ph15 C runtime (1 kHz impedance control + NDOB + safety).

``ph15rt.binding`` mirrors ph15.h with ctypes and checks the ABI on load; the names most
hosts need are re-exported here. (The closed-loop test plant lives in
runtime/python/tests/closed_loop.py; the simulator proper is the top-level sim/.)
"""

from ph15rt.binding import (
    ABI_VERSION,
    NP,
    NPI,
    RECORD_LEN,
    AbiMismatchError,
    Cause,
    ConfigError,
    Controller,
    FaultReaction,
    Flag,
    Law,
    Library,
    LibraryNotFoundError,
    NdobDiscretization,
    NdobMode,
    Ph15Error,
    Reference,
    Status,
    StepOutput,
    assign,
    load,
    open_library,
    to_array,
)

__all__ = [
    "ABI_VERSION",
    "NP",
    "NPI",
    "RECORD_LEN",
    "AbiMismatchError",
    "Cause",
    "ConfigError",
    "Controller",
    "FaultReaction",
    "Flag",
    "Law",
    "Library",
    "LibraryNotFoundError",
    "NdobDiscretization",
    "NdobMode",
    "Ph15Error",
    "Reference",
    "Status",
    "StepOutput",
    "assign",
    "load",
    "open_library",
    "to_array",
]
