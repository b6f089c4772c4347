"""Vision as pure functions: feature detection and matching (``features``), the MSAC affine fit
(``msac``), outline refinement (``silhouette``), localization (``localization``) and drawing
the thesis figures (``drawing``). May import only ``config`` and the foundation modules; never
the simulator.
"""
