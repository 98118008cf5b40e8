"""Compiled (numba) kernels: equations of motion, integrator, event location, step map.

Plain functions of floats and float64 arrays in SI units and radians; no xarray, files or
exceptions for physics. Set ``NUMBA_DISABLE_JIT=1`` to run them as plain Python for debugging.
"""
