"""Running the model: the driver, trackers, history, front detection, steady states.

Modules: :mod:`~osmofilm.run.driver` (:func:`~osmofilm.run.driver.simulate`,
:func:`~osmofilm.run.driver.resume`), :mod:`~osmofilm.run.trackers` (run-time hooks),
:mod:`~osmofilm.run.history` (output samples), :mod:`~osmofilm.run.front` (front
detection), :mod:`~osmofilm.run.steady` (arrested states by Newton's method).
"""
