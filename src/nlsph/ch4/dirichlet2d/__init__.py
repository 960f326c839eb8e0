"""§4.2.1: nonlocal Dirichlet conditions around a circular hole in 2D.

``geometry`` (lens, strip and ball quadratures, the §4.2.1 bracket), ``weights``
(moment-fitted grid weights), ``manufactured`` (u and f = -Delta u), ``solver``
(the three discrete operators and the GMRES solve), ``experiments`` (``run``,
``run_table``, ``check``, tables), ``figures``.
"""

# The boundary treatments of ``solver``, defined here so that the parse (``experiments.levels``)
# reads them without importing the compiled solver.
METHODS = ("proposed", "morris", "constant", "morris_capped", "morris_radial")
