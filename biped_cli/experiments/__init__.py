"""Experiments: a run request and its run.json block (``request``), single-joint and hierarchical
runs (``single``, ``hierarchy``) chosen by ``dispatch``, scenarios keyed by the detected ball
(``scenario``), detection runs (``detection``, ``detection_accuracy``), the walk mission
(``walk``), sweeps: the plan (``sweep``), running it (``parallel``, ``cluster``, a
Ray address checked and probed: ``ray_address``), the
forgetting study's design (``forgetting``), the walk study's grid (``walkstudy``), and run
folders (``runfolder``). May import
``outputs`` and everything below it; never ``report``, ``studies`` or ``cli``.
"""
