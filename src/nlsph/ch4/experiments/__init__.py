"""Chapter-4 experiments, one module each (config key = module = rule = result file).

The 1D experiments (config block ``ch4_1d``) run ``nlsph.ch4.dirichlet1d``; the 2D
ones (block ``ch4_2d``) run ``nlsph.ch4.dirichlet2d``.  Tables and figures live in
those packages' ``tables`` and ``figures`` modules; the wiring is ``nlsph.ch4.registry``.
"""
