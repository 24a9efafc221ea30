"""Figures: one module per figure, all reading datasets only and sharing rtgel.plotting.style."""
