"""The axisymmetric finite-element model of a gelled drop stretched by the acceleration jump (Figs. 2-3).

Modules, lowest first (NGSolve is imported only where it is used, so importing this package is cheap):

* cell — the unit cell (drop + film) as a netgen geometry and mesh (Materials and Methods);
* newton — Newton on the saddle point: chord reuse, the bordered displacement-controlled solve,
  the tangent inertia check;
* material — the elastic laws (neo-Hookean, Mooney-Rivlin, Gent): energies, stress trace, 2W/G;
* neohooke — the incompressible hyperelastic problem: spaces, the Lagrangian, the load, observables;
* continuation — load / displacement continuation through the requested alphas;
* adapt — refinement between continuation steps where det F departs from 1: indicator, marking,
  the state's exact transfer, the refined mesh's equilibrium;
* curves — one drop's lambda(alpha) as a dataset, and the family's dataset;
* figure_drops — FEM runs of the given drops that Figs. 1A and 2B-C show;
* flat_layer — the published check: the elastic Rayleigh-Taylor threshold of a flat bonded layer
  (Mora et al. 2014) found from the same problem's tangent inertia.
"""
