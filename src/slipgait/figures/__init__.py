"""Figures: one module per figure, pure functions from computed data to matplotlib Figures.

They compute nothing new and never call pyplot, so they work without a display.
"""
