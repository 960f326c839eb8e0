"""Chapter 3: nonlocal gradients with half-disk neighbourhoods in Fourier space.

``kernels`` (registered radial kernels, (3.3)), ``symbols`` (Lemma 9-10 symbols of
(3.1), (3.2), (3.8)), ``solvers`` (generic per-mode solves), ``fields`` (Fourier
coefficients on the periodic cell); ``experiments.<name>`` are the pipeline entry
points ``run(cfg)``; ``figures`` draws from the result files only.
"""
