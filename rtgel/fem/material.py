"""The incompressible elastic laws of the FEM: their strain-energy densities and what follows from them.

Each law is a strain-energy density W(I1, I2) of the invariants of C = F^T F,

    I1 = tr C,  I2 = (I1^2 - tr C^2) / 2,

in units of the small-strain shear modulus G (G = 1), written once below like its formula:

* neo_hookean:    W = (G/2)(I1 - 3), the paper's law;
* mooney_rivlin:  W = C1 (I1 - 3) + C2 (I2 - 3) with G = 2 (C1 + C2), set by c2_ratio = C2 / (C1 + C2);
* gent:           W = -(G/2) J_m ln(1 - (I1 - 3) / J_m), neo-Hookean as J_m -> infinity.

The FEM's Lagrangian takes W(F) (rtgel.fem.neohooke, rtgel.fem3d.model: NGSolve differentiates it, so
the residual, the tangent and the Finsler tangent of the stability test all follow the law). The
observables that need W's derivatives W1 = dW/dI1, W2 = dW/dI2 take them from here: with the
Lagrangian W - p (det F - 1) the Cauchy stress is

    sigma = (2 / J) (W1 b + W2 (I1 b - b^2)) - p I,   b = F F^T, J = det F,

which at J = 1 is the textbook 2 W1 b - 2 W2 b^-1 - p' I with p' = p - 2 W2 I2 (Cayley-Hamilton), and
its mean tr(sigma)/3 = (2 W1 I1 + 4 W2 I2) / (3 J) - p (docs/physics.md#material). NGSolve is
imported only where a CoefficientFunction is built, so the config checks can use this module at
start-up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: The laws of config.yaml's fem.material.law, and the parameter each takes (None: none).
LAWS = {"neo_hookean": None, "mooney_rivlin": "c2_ratio", "gent": "J_m"}
#: The law's name in the datasets' `formulation` and `source` attributes.
LAW_NAMES = {"neo_hookean": "neo-Hookean", "mooney_rivlin": "Mooney-Rivlin", "gent": "Gent"}


# -- the strain-energy densities, G = 1 ------------------------------------------------------------


def neo_hookean(I1, I2):
    """W = (G/2)(I1 - 3) (the paper's law; I2 unused)."""
    return 0.5 * (I1 - 3)


def mooney_rivlin(I1, I2, c2_ratio):
    """W = C1 (I1 - 3) + C2 (I2 - 3), G = 2 (C1 + C2) = 1 and C2 / (C1 + C2) = c2_ratio."""
    C1, C2 = mooney_rivlin_constants(c2_ratio)
    return C1 * (I1 - 3) + C2 * (I2 - 3)


def gent(I1, I2, J_m):
    """W = -(G/2) J_m ln(1 - (I1 - 3) / J_m) (I2 unused).

    The energy's barrier: as I1 - 3 approaches J_m (the chains' limiting extensibility) W and the
    stress grow without bound, so no equilibrium reaches it. Beyond it ln is NaN but its derivative
    1/y is finite with the wrong sign, so the residual (which is all Newton sees) would stay finite
    and pull the strain further out: Newton could converge on a state no Gent solid has. The guard
    makes W and every derivative NaN there (NaN * (I1 - 3)), so the residual is not finite and
    Newton rejects the iterate (rtgel.fem.newton), and a sampled observable beyond the barrier is
    NaN, which makes the point not valid (rtgel.fem.validity).
    """
    import ngsolve as ng

    y = 1 - (I1 - 3) / J_m
    return ng.IfPos(y, -0.5 * J_m * ng.log(y), ng.CF(math.nan) * (I1 - 3))


def mooney_rivlin_constants(c2_ratio):
    """(C1, C2) in G of the Mooney-Rivlin law with C2 / (C1 + C2) = c2_ratio and 2 (C1 + C2) = G = 1."""
    return 0.5 * (1 - c2_ratio), 0.5 * c2_ratio


def invariants(F):
    """(I1, I2) of C = F^T F for the 3x3 deformation gradient F (a CoefficientFunction)."""
    import ngsolve as ng

    C = F.trans * F
    I1 = ng.Trace(C)
    return I1, 0.5 * (I1 * I1 - ng.Trace(C * C))


def check_law(law, c2_ratio=None, J_m=None, key: str = "fem.material") -> None:
    """The law is one of LAWS with the parameter it takes and no other, in range; else a ValueError
    naming the config key `key`.<name> (fem.material, or fem3d.material)."""
    key = f"config: {key}"
    if law not in LAWS:
        raise ValueError(f"{key}.law = {law!r} is not one of {list(LAWS)}")
    wanted = LAWS[law]
    given = {"c2_ratio": c2_ratio, "J_m": J_m}
    for name, value in given.items():
        if name == wanted and value is None:
            raise ValueError(f"{key}.{name} is required for law {law}")
        if name != wanted and value is not None:
            raise ValueError(f"{key}.{name} does not apply to law {law} (it takes {wanted or 'no parameter'})")
    value = None if wanted is None else given[wanted]
    if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value)):
        raise ValueError(f"{key}.{wanted} = {value!r} must be a finite number")
    if wanted == "c2_ratio" and not 0 <= value < 1:
        raise ValueError(f"{key}.c2_ratio = {value!r} must lie in [0, 1) (C2 / (C1 + C2); 1 leaves no I1 term)")
    if wanted == "J_m" and not value > 0:
        raise ValueError(f"{key}.J_m = {value!r} must be > 0 (the Gent limit of I1 - 3)")


# -- the law of one run ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Material:
    """One elastic law with its parameter (config.yaml fem.material; docs/physics.md#material).

    law: one of LAWS; c2_ratio: C2 / (C1 + C2) in [0, 1), for mooney_rivlin only; J_m: the Gent
    limit of I1 - 3, > 0 and finite, for gent only. A bad combination is a ValueError naming the
    config key (check_law: fem.material.<key>; from_config names its section's).
    """

    law: str = "neo_hookean"
    c2_ratio: float | None = None
    J_m: float | None = None

    def __post_init__(self):
        check_law(self.law, self.c2_ratio, self.J_m)

    @classmethod
    def from_config(cls, section, key: str = "fem.material") -> "Material":
        """The law of a config.yaml material section (absent or empty: neo-Hookean): fem.material, or
        fem3d.material for the 3D check; `key` is the section the errors name."""
        section = dict(section or {})
        unknown = sorted(set(section) - {"law", "c2_ratio", "J_m"})
        if unknown:
            raise ValueError(f"config: {key}: unknown keys {unknown} (law, c2_ratio, J_m)")
        check_law(section.get("law", "neo_hookean"), section.get("c2_ratio"), section.get("J_m"), key)
        return cls(**section)

    @property
    def parameter(self):
        """The law's parameter (c2_ratio or J_m), None for neo-Hookean."""
        return None if LAWS[self.law] is None else getattr(self, LAWS[self.law])

    def energy_invariants(self, I1, I2):
        """W(I1, I2) / G of the law."""
        if self.law == "neo_hookean":
            return neo_hookean(I1, I2)
        if self.law == "mooney_rivlin":
            return mooney_rivlin(I1, I2, self.c2_ratio)
        return gent(I1, I2, self.J_m)

    def energy(self, F):
        """W(F) / G for the 3x3 deformation gradient F (a CoefficientFunction)."""
        return self.energy_invariants(*invariants(F))

    def kirchhoff_trace(self, I1, I2):
        """tr(J (sigma + p I)) / G = 2 W1 I1 + 4 W2 I2: the trace of the stress that W carries.

        neo-Hookean: W1 = 1/2, so I1 (written so, which keeps the mean stress of the neo-Hookean runs
        the expression it always was); Mooney-Rivlin: W1 = C1, W2 = C2; Gent: W1 = (1/2) / (1 -
        (I1 - 3) / J_m), NaN at and beyond the barrier (see `gent`).
        """
        if self.law == "neo_hookean":
            return I1
        if self.law == "mooney_rivlin":
            C1, C2 = mooney_rivlin_constants(self.c2_ratio)
            return 2 * C1 * I1 + 4 * C2 * I2
        import ngsolve as ng

        y = 1 - (I1 - 3) / self.J_m
        return ng.IfPos(y, I1 / y, ng.CF(math.nan) * I1)

    def mean_stress(self, I1, I2, J, p):
        """sigma_m / G = tr(sigma) / 3 = (2 W1 I1 + 4 W2 I2) / (3 J) - p, p the multiplier of det F = 1."""
        return self.kirchhoff_trace(I1, I2) / (3 * J) - p

    def two_w(self, I1, I2):
        """2W/G of the law at the invariants (I1, I2) (the isochoric ones where J != 1)."""
        return 2 * self.energy_invariants(I1, I2)

    @property
    def description(self) -> str:
        """The law in words with its parameter, for the datasets' `material` attribute."""
        if self.law == "neo_hookean":
            return "neo_hookean: W = (G/2)(I1 - 3)"
        if self.law == "mooney_rivlin":
            C1, C2 = mooney_rivlin_constants(self.c2_ratio)
            return (f"mooney_rivlin: W = C1 (I1 - 3) + C2 (I2 - 3), c2_ratio = C2/(C1 + C2) = {self.c2_ratio:g} "
                    f"(C1 = {C1:g} G, C2 = {C2:g} G)")
        return f"gent: W = -(G/2) J_m ln(1 - (I1 - 3)/J_m), J_m = {self.J_m:g}"

    @property
    def name(self) -> str:
        """The law's name in prose (neo-Hookean, Mooney-Rivlin, Gent)."""
        return LAW_NAMES[self.law]

    def attrs(self) -> dict:
        """The datasets' material attributes: the description, the law, and its parameter if it has one."""
        out = {"material": self.description, "material_law": self.law}
        if self.parameter is not None:
            out[f"material_{LAWS[self.law]}"] = float(self.parameter)
        return out
