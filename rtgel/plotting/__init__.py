"""Figures: one module per figure, named as its rule figure_<name> and its config key plotting.<name>.

Each reads datasets only; figure_data computes the numbers drawn once (rtgel.plotting.common.FigureData,
whose table is the figure's CSV) and plot draws from them in the style of rtgel.plotting.style.
"""
