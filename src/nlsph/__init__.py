"""Replication of H. Lee, *Some Applications of Nonlocal Models to SPH-like Methods* (2021).

Subpackages hold the numerics of one chapter each (``ch2``, ``ch3``, ``ch4``);
``io``, ``rates``, ``config`` and ``plotting`` are the shared pipeline layer.
"""

__version__ = "0.1.0"
