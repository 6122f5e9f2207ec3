"""Studies of results: observables and classification, sweeps, the paper's figures.

Modules: :mod:`~osmofilm.study.analysis` (observables, speeds, classes),
:mod:`~osmofilm.study.sweeps` (parameter sweeps, one module per job),
:mod:`~osmofilm.study.figures` (each of the paper's figures: its builder beside its
drawing; the figure of any run or sweep), :mod:`~osmofilm.study.scenarios` (the
figures as named studies, and running one) and :mod:`~osmofilm.study.plot` (the
figure that fits a file).
"""
