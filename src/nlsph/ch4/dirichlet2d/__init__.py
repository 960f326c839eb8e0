"""§4.2.1: nonlocal Dirichlet conditions around a circular hole in 2D.

``geometry`` (lens, strip and ball quadratures, the §4.2.1 bracket), ``weights``
(moment-fitted grid weights), ``manufactured`` (u and f = -Delta u), ``solver``
(the three discrete operators and the GMRES solve), ``experiments`` (``run``,
``run_table``, ``check``, tables), ``figures``.
"""
