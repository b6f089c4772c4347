"""Finding the ball in an image: pure functions, no files, no simulator.

``features.detect(reference, scene, cfg)`` is the entry point; ``detectors`` builds feature
detectors from the table in ``biped_cli.config.vision``; ``reference``, ``candidates``,
``matching``, ``deblur``, ``msac``, ``silhouette``, ``ballmask`` and ``placer`` are its
steps;
``localization`` maps pixels to the world; ``drawing`` renders the thesis figures from a
``Detection``. Modules here import only
numpy, OpenCV and ``biped_cli.config``, ``errors``, ``atomic`` and ``assets``
(``tests/test_layout.py`` checks it); running a detection and writing its outputs is
``biped_cli.experiments.detection``.
"""
