# The FEM to the paper's tear-off (alpha ~ 20): a config overlay, merged over config.yaml,
#
#     snakemake figures --configfile configs/fem_reach.yaml
#
# P3 + quartic bubbles / discontinuous P2 on a coarser drop mesh, with the base zone (the bonded film
# and the drop's base under the hair, r <= 1.5 l_c, up to 0.05 l_c above the film) meshed at 0.025 l_c
# from the start, and a refinement budget of 40000 dofs. What it reaches, what it costs and how its
# lambda compares with the default's: docs/physics.md#the-base-zone.
fem:
  element: p3bubble_p2disc
  mesh:
    order: 3
    maxh_rel: 0.225
    maxh_max: 0.375
    maxh_min: 0.075
    base_zone_r: 1.5
    base_zone_z: 0.05
    base_zone_h: 0.025
  adapt:
    max_dofs: 40000
