"""The paper's figures, one module each with its builder and its drawing.

Each of :mod:`~osmofilm.study.figures.fig2`, :mod:`~osmofilm.study.figures.fig3`,
:mod:`~osmofilm.study.figures.fig4`, :mod:`~osmofilm.study.figures.figS3`,
:mod:`~osmofilm.study.figures.fig5` and :mod:`~osmofilm.study.figures.fig6` has
``NAME``, ``FIGURE``, ``DESCRIPTION``, a ``build(quick, store, workers,
progress)`` that runs the simulations and reduces them to the figure's Dataset
(storing every parameter the drawing needs in it) and a ``draw(ds)`` that draws
that Dataset; :mod:`osmofilm.study.scenarios` lists them.
:mod:`~osmofilm.study.figures.run` and :mod:`~osmofilm.study.figures.sweep` draw
any single run or sweep, :mod:`~osmofilm.study.figures.style` holds what all
figures share.  No module here chooses a matplotlib backend.
"""
