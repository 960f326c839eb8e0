"""Variable metadata: ``long_name`` and ``units`` for every variable and coordinate.

Every result file must describe each of its variables and coordinates (CF-1.8
``long_name`` and ``units``).  Experiments may set their own attributes; whatever
they leave out is filled here from one table of defaults keyed by variable name,
so a name means the same thing in every file.  A variable with neither its own
attribute nor a default is an error: a new experiment has to describe its new
variables, here or in its own ``attrs``.

Units follow one rule: the thesis' problems are nondimensional, so lengths,
horizons, wave numbers, model times, errors, orders, counts and category labels
carry ``"1"``; measured wall-clock times carry ``"s"`` (or ``"ns"`` where the
experiment says so), angles ``"rad"`` and memory ``"GiB"``.
"""

from __future__ import annotations

from collections.abc import Mapping

__all__ = ["DEFAULTS", "describe", "missing_metadata"]

_ONE = "1"

#: name -> (long_name, units); the defaults filled in by :func:`describe`.
DEFAULTS: dict[str, tuple[str, str]] = {
    # --- coordinates and labels (all chapters)
    "N": ("number of particles (ch2) or of Fourier modes per direction (ch3)", _ONE),
    "a": ("bond length a (delta = 1)", _ONE),
    "delta": ("nonlocal horizon delta (ch2: support radius delta or delta_bar)", _ONE),
    "field": ("test field of the Helmholtz decomposition", _ONE),
    "k": ("radius k = delta |xi| in Fourier space", _ONE),
    "kernel": ("kernel name", _ONE),
    "lame_lambda": ("Lame constant lambda", _ONE),
    "level": ("refinement level index", _ONE),
    "map_op": ("operator shown in the symbol map", _ONE),
    "map_x1": ("x1 of the error-map grid", _ONE),
    "map_x2": ("x2 of the error-map grid", _ONE),
    "method": ("boundary treatment (nonlocal Dirichlet method)", _ONE),
    "model": ("particle model (I or II)", _ONE),
    "n_angle": ("angle of the half-disk direction n", "rad"),
    "nonincreasing": ("kernel profile is nonincreasing", _ONE),
    "op": ("nonlocal gradient operator (half or full disk, modified)", _ONE),
    "path": ("asymptotic-compatibility path delta(h)", _ONE),
    "quantity": ("error quantity", _ONE),
    "route": ("treatment of inhomogeneous Dirichlet data", _ONE),
    "scheme": ("particle scheme number", _ONE),
    "side": ("boundary end (left: x = 0, right: x = 1)", _ONE),
    "xi": ("scaled distance to the boundary, d / delta", _ONE),
    "xi1": ("Fourier mode component xi_1", _ONE),
    "xi2": ("Fourier mode component xi_2", _ONE),
    # --- ch2: particle schemes
    "dt": ("time step Delta t (nondimensional model time)", _ONE),
    "h": ("initial particle spacing 2 pi / N", _ONE),
    "n_steps": ("number of time steps", _ONE),
    "error": ("error against the reference solution", _ONE),
    "interactions": ("particle-neighbour interactions summed over steps", _ONE),
    "ns_per_interaction": ("stepping wall time per particle-neighbour interaction", "ns"),
    "run_time": ("time stepping wall time", "s"),
    # --- ch3: half-disk gradients
    "E_bond": ("bond-based energy 2 int int rho |u(x+a) - u(x)|^2 / a^2", _ONE),
    "E_minus": ("energy with the half-disk gradient G^{-n}", _ONE),
    "E_plus": ("energy with the half-disk gradient G^{n}", _ONE),
    "abs_map": ("|lambda| of the symbol on the Fourier grid", _ONE),
    "closed_form_error": ("max |rho - closed form| / max |rho|", _ONE),
    "energy_error": ("relative error in the energy norm", _ONE),
    "error_N": ("relative error against the reference at fixed delta, by N", _ONE),
    "error_xi_parallel_n": ("relative error for data with xi parallel to n", _ONE),
    "im_anisotropy": ("max |Im lambda - b xi/|xi|| / |lambda| (Lemma 10)", _ONE),
    "initial_projection_error": ("||P_delta u0 - u0|| / ||u0||", _ONE),
    "lower_envelope": ("lower envelope of |lambda| over radii and directions", _ONE),
    "mass": ("||rho||_{L1(-1,1)}", _ONE),
    "max_ratio": ("max |lambda| / |xi| over modes and directions", _ONE),
    "min_abs": ("min |lambda| over lattice modes and directions", _ONE),
    "nonlocal_divergence": ("||D_delta u_delta|| / ||f||", _ONE),
    "p_error": ("relative error of the gradient potential", _ONE),
    "path_N": ("number of Fourier modes per direction on the joint path", _ONE),
    "path_delta": ("horizon delta on the joint path", _ONE),
    "path_discretisation_error": ("discretisation error on the joint path", _ONE),
    "path_error": ("error against the local solution on the joint path", _ONE),
    "potential_bound": ("(||G^n p|| + ||G^{-n} q||) / ||u||", _ONE),
    "profile": ("min over directions of |lambda_1| at radius k", _ONE),
    "q_error": ("relative error of the rotational potential", _ONE),
    "quadrature_check": ("max relative difference of the symbol against 2D quadrature", _ONE),
    "reconstruction_error": ("||G p + J G^{-n} q - u|| / ||u||", _ONE),
    "rho": ("kernel rho_1(a) of (3.25)", _ONE),
    "rho_min": ("minimum of rho_1 on its support", _ONE),
    "rotational_divergence": ("||D^n (J G^{-n} q)|| / ||u||", _ONE),
    "solve_check": ("max relative difference closed form against 3x3 solve", _ONE),
    "velocity_error": ("relative L2(0,T;L2) error of the velocity u_t", _ONE),
    # --- ch4 1D
    "a2_row_margin": ("(A2) row diagonal-dominance margin", _ONE),
    "a2s_margin_continuum": ("(A2s) margin of the continuum operator", _ONE),
    "a2s_margin_discrete": ("(A2s) margin of the discrete operator", _ONE),
    "a3_column_margin": ("(A3) column diagonal-dominance margin", _ONE),
    "a3_column_margin_layer": ("(A3) column margin in the 2 delta layer", _ONE),
    "bound_profile": ("delta^3 b_delta(xi delta)", _ONE),
    "comparison_inverse_min_rel": ("min entry of the comparison-matrix inverse, relative", _ONE),
    "comparison_min_solution": ("min of v solving P v = 1 (comparison principle)", _ONE),
    "discretization_error": ("grid-difference estimate of the discretization error", _ONE),
    "discretization_error_by_kernel": ("discretization error estimate, by kernel", _ONE),
    "discretization_error_inhomogeneous": ("discretization error estimate, inhomogeneous data",
                                           _ONE),
    "discretization_order": ("observed order in h of the grid differences", _ONE),
    "error_by_kernel": ("||u_delta - u||_inf, by kernel", _ONE),
    "error_inhomogeneous": ("||u_delta - u||_inf, inhomogeneous data", _ONE),
    "error_level": ("||u_delta - u||_inf on each grid level", _ONE),
    "error_level_inhomogeneous": ("||u_delta - u||_inf on each grid level, inhomogeneous data",
                                  _ONE),
    "error_profile": ("u_delta - u near the boundary", _ONE),
    "grid_m": ("grid ratio delta / h", _ONE),
    "lemma18_margin": ("min delta^3 (w~^s - rho_delta) over layer pairs (Lemma 18)", _ONE),
    "lemma18_rho_moment": ("second moment of the radial kernel rho of Lemma 18", _ONE),
    "lemma19_constant": ("constant C of Lemma 19 (row excess >= C delta b_delta)", _ONE),
    "lemma20_ratio": ("max |T| / (delta^3 b_delta + delta^2) (Lemma 20)", _ONE),
    "n_nodes": ("number of grid nodes", _ONE),
    "norm2_inverse": ("trapezoid-weighted 2-norm of the inverse operator (Prop. 8)", _ONE),
    "norm2_comparison_inverse": ("trapezoid-weighted 2-norm of the comparison-operator inverse "
                                 "(Prop. 7)", _ONE),
    "norm_inf_comparison_inverse": ("inf-norm of the comparison-matrix inverse", _ONE),
    "norm_inf_inverse": ("inf-norm of the inverse operator", _ONE),
    "route_difference": ("max |u_lifting - u_modified_gradient|", _ONE),
    "theorem11_excess_rel": ("max (|N^-1| - P^-1), relative (Theorem 11)", _ONE),
    "truncation": ("truncation error T_delta near the boundary (Lemma 20)", _ONE),
    "truncation_bulk_max": ("max |T| on [delta, 1 - delta]", _ONE),
    "truncation_layer_max": ("max |T| on the boundary layers", _ONE),
    "u_exact_profile": ("exact solution u near the boundary", _ONE),
    "u_profile": ("nonlocal solution u_delta near the boundary", _ONE),
    # --- ch4 2D
    "assemble_s": ("assembly wall time, finer grid", "s"),
    "error_coarse": ("max error on the coarser grid h = delta / h_ratio", _ONE),
    "discretization_error_l2": ("cut-cell L2 norm of u_h - u_{h/2}, coarser grid", _ONE),
    "error_l2": ("||u_delta,h - u||_2 on the domain (cut-cell rule), finer grid", _ONE),
    "error_l2_coarse": ("||u_delta,h - u||_2 on the coarser grid h = delta / h_ratio", _ONE),
    "error_l2_quadrature": ("relative estimate of the quadrature error of error_l2", _ONE),
    "error_map": ("u_delta,h - u on the map grid", _ONE),
    "expected_order": ("order the thesis predicts", _ONE),
    "iterations": ("GMRES iterations, finer grid", _ONE),
    "iterations_coarse": ("GMRES iterations, coarser grid", _ONE),
    "method_difference": ("|value_quad - value| / |value|", _ONE),
    "morris_truncation": ("continuum Morris truncation error at x*", _ONE),
    "n_unknowns": ("number of unknowns, finer grid", _ONE),
    "paper_value": ("value printed in the thesis (section 4.2.1)", _ONE),
    "peak_rss_gib": ("process peak resident memory", "GiB"),
    "r_max": ("|x| where the error is largest", _ONE),
    "relative_difference": ("(paper_value - value) / value", _ONE),
    "scaled_value": ("value / delta^3", _ONE),
    "theta_max": ("polar angle where the error is largest", "rad"),
    "thesis_leading_term": ("leading term w d1u(x*) value of section 4.2.1", _ONE),
    "time_coarse_s": ("solve wall time, coarser grid", "s"),
    "time_s": ("solve wall time (assembly, AMG set-up, GMRES), finer grid", "s"),
    "truncation_bulk": ("max |A_h u - f| away from the hole", _ONE),
    "truncation_layer": ("max |A_h u - f| in the layer |x| < 1 + delta", _ONE),
    "value": ("eps |B_delta(x*) intersect U| (closed form)", _ONE),
    "value_quad": ("eps |B_delta(x*) intersect U| (chord-wise quadrature)", _ONE),
    "x1_max": ("x1 where the error is largest", _ONE),
    "x2_max": ("x2 where the error is largest", _ONE),
}


def _own(attrs: Mapping, key: str, name: str) -> bool:
    """True when ``attrs[key]`` is set and says more than the variable name."""
    value = attrs.get(key)
    if value is None or (isinstance(value, str) and not value.strip()):
        return False
    return not (key == "long_name" and value == name)


def missing_metadata(ds, defaults: Mapping[str, tuple[str, str]] | None = None
                     ) -> dict[str, list[str]]:
    """Variables and coordinates of ``ds`` that would stay undescribed.

    Parameters
    ----------
    ds : xarray.Dataset
    defaults : mapping, optional
        name -> (long_name, units); :data:`DEFAULTS` unless given.

    Returns
    -------
    dict
        name -> the attributes (``"long_name"``, ``"units"``) that the variable
        lacks and that no default supplies; empty when everything is described.
    """
    defaults = DEFAULTS if defaults is None else defaults
    out = {}
    for name, var in ds.variables.items():
        lacking = [key for key in ("long_name", "units")
                   if not _own(var.attrs, key, str(name)) and str(name) not in defaults]
        if lacking:
            out[str(name)] = lacking
    return out


def describe(ds, defaults: Mapping[str, tuple[str, str]] | None = None, *,
             strict: bool = True):
    """Return a copy of ``ds`` whose variables and coordinates all have long_name and units.

    Parameters
    ----------
    ds : xarray.Dataset
        A result Dataset; attributes the experiment set are kept, except a
        ``long_name`` equal to the variable name (it says nothing), which the
        default replaces.
    defaults : mapping, optional
        name -> (long_name, units); :data:`DEFAULTS` unless given.
    strict : bool, optional
        When True (the default), raise if a variable has neither its own attribute
        nor a default.

    Returns
    -------
    xarray.Dataset
        A shallow copy with the attributes filled in.

    Raises
    ------
    ValueError
        Naming each undescribed variable and the attribute it lacks.

    Examples
    --------
    >>> import numpy as np, xarray as xr
    >>> ds = describe(xr.Dataset({"error": ("delta", np.ones(2))}, {"delta": [0.1, 0.05]}))
    >>> ds.delta.attrs["units"], ds.error.attrs["long_name"]
    ('1', 'error against the reference solution')
    """
    defaults = DEFAULTS if defaults is None else defaults
    if strict:
        missing = missing_metadata(ds, defaults)
        if missing:
            listed = "; ".join(f"{n} (no {' or '.join(k)})" for n, k in sorted(missing.items()))
            raise ValueError(
                f"undescribed variables: {listed}. Set attrs['long_name'] and attrs['units'] "
                "in the experiment or add the name to nlsph.pipeline.metadata.DEFAULTS")
    ds = ds.copy()
    for name, var in ds.variables.items():
        default = defaults.get(str(name))
        if default is None:
            continue
        for key, value in zip(("long_name", "units"), default, strict=True):
            if not _own(var.attrs, key, str(name)):
                var.attrs[key] = value
    return ds
