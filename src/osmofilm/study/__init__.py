"""Studies of results: observables and classification, sweeps, the paper's figures.

Modules: :mod:`~osmofilm.study.analysis` (observables, speeds, classes),
:mod:`~osmofilm.study.sweeps` (parameter sweeps), :mod:`~osmofilm.study.scenarios`
(the paper's figures as data), :mod:`~osmofilm.study.plot` (their drawings).
"""
