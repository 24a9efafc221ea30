"""The workflow's configuration read into the library: FEM job keys and solver settings.

Kept apart from the physics modules: this is glue between config.yaml and the library.
"""

from __future__ import annotations


def settings_from_config(fem_cfg):
    """(MeshSpec, NewtonSettings, ContinuationSettings) from config.yaml's `fem` section."""
    from .fem.cell import MeshSpec
    from .fem.continuation import ContinuationSettings
    from .fem.newton import NewtonSettings

    return (
        MeshSpec(**fem_cfg["mesh"]),
        NewtonSettings(**fem_cfg["newton"]),
        ContinuationSettings(**fem_cfg["continuation"]),
    )


def shape_keys(shapes_cfg) -> list[str]:
    """Job keys of the shape family, known before the shapes exist: 'h<value>' per configured
    h0/l_c (as written with %g) and 'limit' for the stability-limit drop if it is included."""
    keys = [f"h{float(v):g}" for v in sorted(set(float(v) for v in shapes_cfg["h0_over_lc"]))]
    if shapes_cfg.get("include_stability_limit", False):
        keys.append("limit")
    return keys
