"""Experiments: a run request and its run.json block (``request``), single-joint and hierarchical
runs (``single``, ``hierarchy``) chosen by ``dispatch``, scenarios keyed by the detected ball
(``scenario``), detection runs (``detection``, ``detection_accuracy``), sweeps (``sweep``), the
forgetting study's design (``forgetting``) and run folders (``runfolder``). May import
``outputs`` and everything below it; never ``report``, ``studies`` or ``cli``.
"""
