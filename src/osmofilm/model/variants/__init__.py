"""The models osmofilm ships, one file each; every file registers itself.

:mod:`~osmofilm.model.variants.paper` (the paper's model, the default),
:mod:`~osmofilm.model.variants.wetting_23` (another wetting energy).  A new file
here, or an entry point of the group ``osmofilm.models`` in another package, is
found by :func:`osmofilm.model.spec.get_model` without touching any other module.
"""
