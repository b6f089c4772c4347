"""Vision settings: feature detection, matching, transform fitting, camera and scene.

Numbers from the thesis carry their section; the rest were chosen by measurement with
``benchmarks/bench_vision.py`` and ``tests/test_vision.py`` (see ``docs/vision.md``).
"""

# size: one frozen dataclass holds every vision setting with its help text and source (config
# is data, parsed once); splitting it would split one section of the config file

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from biped_cli.config.limits import MAX_IMAGE_PX
from biped_cli.config.ranges import check_ranges, ranged

# Every detector is one entry here: its OpenCV factory (under cv2), the keyword that limits
# its points (None: no limit, the strongest are kept afterwards), its settings, its descriptor
# norm and the typical size of its descriptor distances (for the threshold matching mode).
DETECTORS: dict[str, dict[str, Any]] = {
    "orb": {"factory": "ORB_create", "points_arg": "nfeatures", "norm": "hamming",
            "descriptor_scale": 256.0,
            "params": {"scaleFactor": 1.2, "nlevels": 6, "edgeThreshold": 15, "patchSize": 15,
                       "fastThreshold": 12}},
    "sift": {"factory": "SIFT_create", "points_arg": "nfeatures", "norm": "l2",
             "descriptor_scale": 512.0, "params": {"contrastThreshold": 0.02,
                                                   "edgeThreshold": 12}},
    "surf": {"factory": "xfeatures2d.SURF_create", "points_arg": None, "norm": "l2",
             "descriptor_scale": 1.0, "params": {"hessianThreshold": 100, "extended": False}},
}
MATCH_MODES = ("ratio", "threshold")
RANGINGS = ("camera", "depth")
RANGING_CUES = ("both", "size", "ground")
TRANSFORMS = ("affine", "similarity")
OUTLINE_CUES = ("colour", "grey")


def _f(default: Any, help: str, source: str = "our choice") -> Any:
    """A dataclass field with help text and where its default comes from."""
    return field(default=default, metadata={"help": help, "source": source})


@dataclass(frozen=True)
class VisionConfig:
    """Vision section of the configuration (thesis ch. 5.2, 5.3, 6.4, 9.2)."""

    detector: str = _f("orb", "feature detector/descriptor: orb, sift, or surf (needs a "
                       "contrib build with cv2.xfeatures2d)", "measured, docs/vision.md; "
                       "thesis 6.3.1 used SURF")
    n_reference_points: int = _f(200, "strongest feature points kept in the reference image",
                                 "thesis 9.2 Fig 9.8")
    n_scene_points: int = _f(400, "strongest feature points kept per scene image or region",
                             "thesis 9.2 Fig 9.9")
    match_mode: str = _f("ratio", "putative matching: ratio (nearest/second-nearest test) or "
                         "threshold (nearest neighbour under a distance, as thesis App. D)",
                         "measured; thesis App. D uses both plain and 'Threshold'")
    ratio_threshold: float = _f(0.85, "ratio test: keep a match if best < ratio * second best",
                                "measured")
    knn_candidates: int = _f(2, "putative matches kept per reference point: the k nearest "
                             "scene points that pass the test (a soccer ball repeats its "
                             "panels, so the nearest is often a twin of the right one)", "measured")
    distance_threshold: float = _f(0.45, "threshold mode: max descriptor distance, as a fraction "
                                   "of the descriptor's typical scale (SIFT 512, ORB 256 bits)",
                                   "measured")
    transform: str = _f("similarity", "model fitted to the matches: similarity (4 dof: a "
                        "sphere images as a circle) or affine (6 dof, as thesis App. D; it "
                        "extrapolates badly from the one-sided matches of a ball cut by the "
                        "frame edge)", "measured, docs/vision.md; thesis App. D used affine")
    reprojection_px: float = _f(3.0, "inlier distance in reference pixels", "measured")
    max_iterations: int = _f(1000, "MSAC samples drawn per region (thesis App. D: MSAC via "
                             "estimateGeometricTransform)", "measured")
    seed: int = _f(0, "seed of the MSAC sampling (same frame, same answer)", "our choice")
    min_inliers: int = _f(7, "fewest inlier matches to accept a detection", "measured")
    min_inlier_ratio: float = _f(0.15, "fewest inliers as a fraction of putative matches",
                                 "measured")
    max_anisotropy: float = _f(1.8, "verification: largest ratio of the transform's two scale "
                               "factors (a sphere looks round from anywhere)", "measured")
    min_ncc: float = _f(0.45, "verification: least normalized cross-correlation between the "
                        "warped reference and the scene inside the ball", "measured")
    reference_scales: tuple[float, ...] = _f((1.0, 0.6, 0.35), "reference pyramid: scales at "
                                             "which reference features are extracted", "measured")
    view_tilt_deg: float = _f(35.0, "synthesised reference views: how far off the reference's "
                              "line of sight (deg) they see the ball", "measured, "
                              "docs/vision.md")
    view_directions_deg: tuple[float, ...] = _f((18.0, 54.0), "synthesised reference views: "
                                                "the image directions (deg) of their tilt; "
                                                "empty: the reference alone", "measured")
    view_scales: tuple[float, ...] = _f((1.0, 0.6, 0.35), "reference pyramid of each "
                                        "synthesised view", "measured")
    views_fitted: int = ranged(2, "synthesised views fitted per candidate after the "
                               "reference's own points, most matched first (1: only the "
                               "most matched, as before; a 3-D ball's matches often favour "
                               "the view that does not fit it)", "measured, docs/vision.md",
                               lo=0, hi=64)
    region_target_px: int = _f(160, "candidate regions are resized so the object is this wide",
                               "measured")
    region_retry_px: tuple[float, ...] = _f((80.0,), "when a region does not verify at "
                                            "region_target_px, it is described again at "
                                            "each of these widths (px): a small blurred "
                                            "ball upscaled less keeps corners; empty: no "
                                            "retry", "measured, docs/vision.md")
    region_retry_min_ncc: float = _f(0.65, "least correlation a region described again at a "
                                     "region_retry_px width must reach (its fewer pixels let "
                                     "chance patterns correlate more)", "measured")
    region_retry_min_inliers: int = _f(8, "fewest inliers a region described again at a "
                                       "region_retry_px width must have", "measured")
    deblur_lengths_px: tuple[float, ...] = ranged((3.0, 5.0, 7.0, 9.0), "when a small region "
                                                  "verifies no other way, it is searched again "
                                                  "with a motion blur of each of these lengths "
                                                  "(px, along the region's smoothest direction) "
                                                  "undone; empty: never",
                                                  "measured, docs/vision.md", lo=1.0, hi=64.0)
    deblur_nsr: float = ranged(0.02, "noise-to-signal ratio of the Wiener filter that undoes "
                               "the blur", "measured", lo=1e-4, hi=1.0)
    work_max_px: int = _f(640, "detection works on the frame scaled down so its longer side is "
                          "at most this (px); results are in the frame's own pixels, and the "
                          "time per frame is bounded whatever the photo's size", "measured")
    search_scales: tuple[float, ...] = _f((0.5, 2.0), "when the work-size frame yields no ball, "
                                          "it is searched again scaled by each of these "
                                          "(vote candidates only): 0.5 finds large balls on "
                                          "fine texture, 2 small and blurred ones",
                                          "measured, docs/vision.md")
    frame_points: int = _f(1000, "strongest points of the whole (work-size) frame whose "
                           "matches vote for ball centres and sizes", "measured")
    vote_candidates: int = _f(4, "most ball candidates taken from the match votes (0: none)",
                              "measured")
    region_max_candidates: int = _f(4, "most high-contrast blob regions examined per frame, "
                                    "after the vote candidates", "measured")
    contrast_peaks: int = _f(4, "most centre-surround contrast peaks (small balls on fine "
                             "texture) examined per frame, after the contrast blobs",
                             "measured, docs/vision.md")
    contrast_peak_min: float = _f(15.0, "least contrast of a peak: grey-level std inside "
                                  "minus around it", "measured")
    contrast_peak_margin: float = ranged(1.7, "a contrast peak's region reaches this many "
                                         "of its radii from its centre (the peak's place "
                                         "and radius are coarse)", "measured, "
                                         "docs/vision.md", lo=1.0, hi=5.0)
    region_max_radius_px: float = _f(40.0, "candidates are described afresh, upscaled, only "
                                     "when the ball's radius is under this (work px); larger "
                                     "balls have points enough in the whole frame", "measured")
    large_regions: bool = _f(True, "candidates too large to be described afresh upscaled "
                             "(a vote peak over region_max_radius_px, a wide contrast peak) "
                             "are described afresh too when the whole frame's points do not "
                             "verify them (a vote peak's region at the retry's bar): on "
                             "gravel or a star field the texture takes the frame's strongest "
                             "points; false: as before", "measured, docs/vision.md")
    region_px_at_scale: bool = _f(True, "region_max_radius_px holds in work px on an "
                                  "enlarged search_scales copy too: a vote peak of the 2x "
                                  "copy up to twice as wide there is described afresh, at the "
                                  "retry's bar (a small 3-D or blurred ball's only candidate "
                                  "is often the 2x copy's, with its radius over-estimated); "
                                  "false: only up to region_max_radius_px in the copy's own "
                                  "px, as before", "measured, docs/vision.md")
    region_min_px: int = _f(10, "smallest candidate region side in the frame (px)", "measured")
    region_contrast: float = _f(30.0, "local grey-level std that marks a textured candidate "
                                "region", "measured")
    refine_outline: bool = _f(True, "refine the centre on the ball's round outline near the "
                              "matched position (the ball may show another side than the "
                              "reference)", "measured")
    outline_cue: str = _f("colour", "what the outline refinement fits: colour (the ball's "
                          "rim on a ball-vs-ground colour model learnt around the detection) "
                          "or grey (grey-level edges); colour falls back to grey",
                          "measured, docs/vision.md")
    outline_ellipse: bool = _f(False, "fit the colour outline as the ellipse a sphere makes "
                               "off the optical axis, as the grey outline is, not a circle: at "
                               "the frame's corner a ball is elongated by up to ~1.2 at a 60 "
                               "deg field of view, and a circle fitted to one cut by the frame "
                               "grows out of it (true places that ball right, but then the "
                               "free walk's report grid loses it: the walker drops a ball cut "
                               "by the frame; so not the default)", "measured, docs/vision.md")
    disc_fallback_ncc: float = _f(0.82, "when the colour outline's edges give no outline, "
                                  "a fit correlating under this takes the disc of the most "
                                  "ball-like colour instead (a fit correlating better is "
                                  "nearer the reference's side: its own centre is kept)",
                                  "measured, docs/vision.md")
    learned_placer: bool = _f(True, "after the outline, a small network trained on the tune "
                              "part of the ball set (vision/placer.py) scores circles about "
                              "the fit and may move the centre (see placer_margin)",
                              "measured, docs/vision.md")
    placer_model: str = ranged("fit", "the learned placer's network: first (centre-only "
                               "labels; data/ball_placer.npz) or fit (circles labelled ball "
                               "only with the right centre and radius, reading the transform's "
                               "fit too; data/ball_placer_fit.npz, with placer_margin 1: more "
                               "balls of the set; the free walker then needs "
                               "free.look_cut_max_radii 0.15 for a near ball its circle puts "
                               "past the frame's edge; keep outline_min_radius and "
                               "placer_min_radius at 0.85 with it: it knows the radius)",
                               "measured, tune part only (docs/vision.md)",
                               choices=("fit", "first"))
    placer_margin: float = _f(1.0, "the learned placer's best circle replaces the outline's "
                              "only when it scores this many logits higher (1 for the fit "
                              "model, 3 for the first)",
                              "measured, tune part only (docs/vision.md)")
    trusted_ncc: float = _f(0.85, "the fitted centre is kept, not refined on the outline, when "
                            "the warped reference correlates at least this well (the scene "
                            "shows the reference's side)", "measured")
    measure_outline: bool = _f(True, "measure the ball's radius on its outline (sub-pixel) "
                               "rather than take the fitted transform's scale, which "
                               "perspective makes a few % small (ranging by size needs it)",
                               "measured, docs/vision.md")
    outline_radius_tolerance: float = _f(0.15, "the outline's radius is kept only within this "
                                         "fraction of the transform's (else clutter won)",
                                         "measured")
    outline_min_radius: float = ranged(0.85, "the outline refinement's smallest radius "
                                       "searched (before its fine steps of a few %), in "
                                       "the transform's radii divided by its anisotropy: "
                                       "0.97 places more 3-D balls on dark ground (a "
                                       "smaller circle fits their lit panels; held out 751 "
                                       "-> 758/800 with placer_min_radius 0.97) but makes "
                                       "a near tumbled rendered ball's radius 22 % large, "
                                       "so not the default", "measured (docs/vision.md)",
                                       lo=0.5, hi=1.1)
    placer_min_radius: float = ranged(0.85, "the learned placer's smallest circle radius "
                                      "searched (before its fine step of 4 %), in the "
                                      "transform's radii (see outline_min_radius)",
                                      "measured (docs/vision.md)", lo=0.5, hi=1.1)
    outline_search: float = _f(0.8, "outline search window half-size, in ball radii",
                               "measured")
    ranging: str = _f("camera", "how the ball's position is found from its detection: camera "
                      "(the camera model alone: the ball's apparent size and the ray through "
                      "its centre against the ground, at the estimated camera pose) or depth "
                      "(the renderer's depth buffer: an idealised, noise-free depth sensor a "
                      "monocular robot does not have)", "issue 19; thesis 4.6, 5.3")
    ranging_cues: str = _f("both", "camera ranging cues: both (inverse-variance mean), size "
                           "(apparent radius only) or ground (ray against the ground only)",
                           "measured, docs/vision.md")
    ranging_radius_sigma: float = _f(0.02, "camera ranging: relative standard deviation of the "
                                     "detected radius (the size cue's error model)",
                                     "measured, benchmarks/bench_ranging.py")
    ranging_pixel_sigma_px: float = _f(0.5, "camera ranging: standard deviation of a measured "
                                       "pixel position (px)", "measured")
    ranging_pitch_sigma_deg: float = _f(0.3, "camera ranging: standard deviation of the "
                                        "estimated camera pitch (deg; the ground cue's error "
                                        "model)", "measured, benchmarks/bench_ranging.py")
    ranging_height_sigma_m: float = _f(0.005, "camera ranging: standard deviation of the "
                                       "estimated camera height (m)", "measured")
    ranging_max_disagreement: float = _f(4.0, "camera ranging: cues further apart than this "
                                         "many standard deviations mean one is wrong; the one "
                                         "with the smaller standard deviation is kept alone",
                                         "our choice")
    ball_radius_m: float = _f(0.11, "soccer-ball radius (size 5 ball)", "FIFA size 5; digest §7")
    ball_default_xy: tuple[float, ...] = _f((1.5, 0.0), "default ball position, world x y (m)",
                                            "thesis 10.2: one ball straight ahead")
    image_width: int = ranged(640, "camera image width (px)", "our choice", lo=16,
                              hi=MAX_IMAGE_PX)
    image_height: int = ranged(480, "camera image height (px)", "our choice", lo=16,
                               hi=MAX_IMAGE_PX)
    fov_deg: float = _f(60.0, "camera vertical field of view (deg)", "our choice")
    camera_height_m: float = _f(0.95, "default camera height when the URDF has no camera_link",
                                "torso front, digest §2 segment heights")
    camera_forward_m: float = _f(0.08, "default camera offset ahead of the robot origin (m)",
                                 "torso front, digest §2 (torso 150 mm deep)")
    camera_pitch_deg: float = _f(42.0, "default camera pitch below horizontal (deg): sees the "
                                 "ground from 0.5 m to beyond 2.5 m", "our choice")
    near_m: float = _f(0.05, "renderer near clipping plane (m)", "our choice")
    far_m: float = _f(20.0, "renderer far clipping plane (m)", "our choice")
    paint_ground: bool = _f(True, "draw the rendered ground plane from its texture in closed "
                            "form (sim/ground.py: TinyRenderer's pixels at all but ~0.1 %, "
                            "about 5x sooner a frame); false: PyBullet's renderer draws it",
                            "measured, tests/test_ground.py")
    reference_px: int = _f(240, "side of the generated reference image (px)", "our choice")
    scenario_grid_m: float = _f(0.25, "ball positions are rounded to this grid to name the "
                                "lookup-store scenario", "thesis 9.3.1 (scenario = position)")

    def validate(self) -> list[str]:
        """Human-readable problems with these settings (empty when fine)."""
        problems = check_ranges("vision", self)
        choices = {"detector": DETECTORS, "match_mode": MATCH_MODES, "transform": TRANSFORMS,
                   "ranging": RANGINGS, "ranging_cues": RANGING_CUES,
                   "outline_cue": OUTLINE_CUES}
        for name, allowed in choices.items():
            if getattr(self, name) not in allowed:
                problems.append(f"vision.{name} is {getattr(self, name)!r}; use one of "
                                f"{', '.join(allowed)}")
        positive = ("n_reference_points", "n_scene_points", "reprojection_px", "max_iterations",
                    "ball_radius_m", "region_target_px",
                    "region_min_px", "near_m", "scenario_grid_m",
                    "reference_px", "knn_candidates", "distance_threshold", "outline_search",
                    "frame_points", "region_max_radius_px", "ranging_radius_sigma",
                    "ranging_pixel_sigma_px", "ranging_max_disagreement",
                    "outline_radius_tolerance")
        problems += [f"vision.{n} must be > 0, got {getattr(self, n)}" for n in positive
                     if not getattr(self, n) > 0]
        if not 0.0 < self.ratio_threshold <= 1.0:
            problems.append(f"vision.ratio_threshold must be in (0, 1], got {self.ratio_threshold}")
        if not 0.0 <= self.min_inlier_ratio <= 1.0:
            problems.append(f"vision.min_inlier_ratio must be in [0, 1], got "
                            f"{self.min_inlier_ratio}")
        if self.work_max_px < 64:
            problems.append(f"vision.work_max_px must be >= 64, got {self.work_max_px}")
        if self.vote_candidates < 0 or self.region_max_candidates < 0:
            problems.append("vision.vote_candidates and vision.region_max_candidates must be "
                            ">= 0")
        if self.min_inliers < 3:
            problems.append(f"vision.min_inliers must be >= 3 (an affine needs 3), got "
                            f"{self.min_inliers}")
        if self.max_anisotropy < 1.0:
            problems.append(f"vision.max_anisotropy must be >= 1, got {self.max_anisotropy}")
        if not -1.0 <= self.min_ncc <= 1.0:
            problems.append(f"vision.min_ncc must be in [-1, 1], got {self.min_ncc}")
        if any(not 0 < s <= 4 for s in self.search_scales):
            problems.append(f"vision.search_scales must each be in (0, 4], got "
                            f"{self.search_scales}")
        if not self.reference_scales or any(not 0 < s <= 4 for s in self.reference_scales):
            problems.append(f"vision.reference_scales must be non-empty, each in (0, 4], got "
                            f"{self.reference_scales}")
        problems += self._view_problems()
        if len(self.ball_default_xy) != 2:
            problems.append(f"vision.ball_default_xy needs 2 numbers (x y), got "
                            f"{self.ball_default_xy}")
        if not 1.0 <= self.fov_deg <= 170.0:
            problems.append(f"vision.fov_deg must be in [1, 170], got {self.fov_deg}")
        if not -89.0 <= self.camera_pitch_deg <= 89.0:
            problems.append(f"vision.camera_pitch_deg must be in [-89, 89], got "
                            f"{self.camera_pitch_deg}")
        if self.ranging_pitch_sigma_deg < 0 or self.ranging_height_sigma_m < 0:
            problems.append("vision.ranging_pitch_sigma_deg and vision.ranging_height_sigma_m "
                            "must be >= 0")
        if self.far_m <= self.near_m:
            problems.append(f"vision.far_m ({self.far_m}) must exceed near_m ({self.near_m})")
        if self.camera_height_m <= 0:
            problems.append(f"vision.camera_height_m must be > 0, got {self.camera_height_m}")
        return problems

    def _view_problems(self) -> list[str]:
        """Problems with the synthesised views and contrast peaks (issue 19)."""
        problems = []
        if not 0.0 <= self.view_tilt_deg <= 60.0:
            problems.append(f"vision.view_tilt_deg must be in [0, 60], got {self.view_tilt_deg}")
        if not self.view_scales or any(not 0 < s <= 4 for s in self.view_scales):
            problems.append(f"vision.view_scales must be non-empty, each in (0, 4], got "
                            f"{self.view_scales}")
        if any(not 16 <= t <= 1024 for t in self.region_retry_px):
            problems.append(f"vision.region_retry_px must each be in [16, 1024], got "
                            f"{self.region_retry_px}")
        if self.region_retry_min_inliers < 3:
            problems.append(f"vision.region_retry_min_inliers must be >= 3, got "
                            f"{self.region_retry_min_inliers}")
        if not -1.0 <= self.region_retry_min_ncc <= 1.0:
            problems.append(f"vision.region_retry_min_ncc must be in [-1, 1], got "
                            f"{self.region_retry_min_ncc}")
        if self.contrast_peaks < 0 or self.contrast_peak_min < 0:
            problems.append("vision.contrast_peaks and vision.contrast_peak_min must be >= 0")
        return problems
