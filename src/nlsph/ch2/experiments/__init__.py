"""Chapter-2 experiments, one module each (config key = module = rule = result file).

All five run the particle schemes of ``nlsph.ch2.runs`` with their own config block;
tables are in ``nlsph.ch2.tables``, figures in ``nlsph.ch2.figures``, the wiring in
``nlsph.ch2.registry``.
"""
