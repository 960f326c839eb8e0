"""Chapter 4: nonlocal Dirichlet boundary conditions."""
