"""The 3D check of the axisymmetric cell: the hexagonal unit cell of the drop lattice (paper Figs. 2-3).

Modules, lowest first (NGSolve is imported only where it is used):

* wedge — the 30-degree wedge of the hexagonal (or circular) cell as a netgen.occ solid and mesh;
* model — the incompressible neo-Hookean problem on it, with the walls' normal constraints;
* check — lambda_hex(alpha) against lambda_axi(alpha) for a few drops, as a dataset.
"""
