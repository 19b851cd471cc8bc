"""hairbench_analysis: reads hairbench's binary files and results; draws figures.

Scripts here only read what the C++ side wrote; they never re-measure.
"""
