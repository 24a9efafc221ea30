"""rtgel: elastic amplification of the Rayleigh-Taylor instability in solidifying melts.

The physics library behind the workflow (Jambon-Puillet, Royer Piechaud & Brun, PNAS 118,
e2020701118, 2021). Inside the library every quantity is dimensionless: lengths in the capillary
length l_c (or in h0), stresses in the shear modulus G. SI units appear only in rtgel.params.
"""

__version__ = "0.1.0"
