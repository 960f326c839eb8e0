"""Chapter-4 Dirichlet methods as SPH-like particle schemes (beyond the thesis).

``layouts``  particles (uniform, perturbed), volumes and ghost particles in 1D and 2D;
``schemes``  the particle operators of ``proposed``, ``constant``, ``morris`` and its
             variants, assembled as sparse matrices from a cKDTree neighbour search;
``experiments``  the sweeps of ``dirichlet_particles_1d`` and ``dirichlet_particles_2d``.
"""

# The methods of ``schemes`` per dimension, defined here so that the parse (``experiments.check``)
# reads them without importing scipy.
METHODS_1D = ("proposed", "proposed_volfrac", "constant", "morris", "morris_capped")
METHODS_2D = ("proposed", "proposed_volfrac", "constant", "morris", "morris_capped", "morris_radial")
