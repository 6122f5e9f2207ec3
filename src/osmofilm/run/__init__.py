"""Running the model: its configuration, the mesh strategies, the driver, trackers.

Modules: :mod:`~osmofilm.run.config` (:class:`~osmofilm.run.config.RunConfig`, the
one configuration of a run, and its blocks), :mod:`~osmofilm.run.meshes` (how the
mesh follows the front: fixed, regrid, moving), :mod:`~osmofilm.run.driver`
(:func:`~osmofilm.run.driver.simulate`, :func:`~osmofilm.run.driver.resume`),
:mod:`~osmofilm.run.trackers` (run-time hooks: progress, checkpoints, stop rules),
:mod:`~osmofilm.run.history` (output samples), :mod:`~osmofilm.run.front` (front
detection), :mod:`~osmofilm.run.steady` (arrested states by Newton's method, the
front position an unknown), :mod:`~osmofilm.run.fronts` (travelling fronts in the
co-moving frame), :mod:`~osmofilm.run.continuation` (their branches in a parameter,
the arrest boundary g_c(s)), :mod:`~osmofilm.run.branches` (every arrested state at
one (s, g), stable and unstable).
"""
