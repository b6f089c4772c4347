"""A learned placer: where the ball's centre is, scored by a small network over its outline.

Feature matching has said *that* the ball is there and about where; the colour outline
(``ballmask``) places it, but on a 3-D shaded ball its dark side merges with dark ground and
the hand-made edge score follows the lit side. Here a circle (centre, radius) is described by
what lies along it: on 48 rays, the ball-probability map (``ballmask.ball_probability``) at
seven radii from 0.6 to 1.4 of the circle's, the radial grey-level derivative at three radii
about it, and the per-ray contrast across it, each pooled over the rays by quantiles (so any
light direction and any occluded side look alike). A one-hidden-layer network, trained only
on the tune part of the ball set (``benchmarks/learn_placer.py``: circles drawn about the
true ones, near = ball, farther than 0.2 radii = not), scores circles; ``search`` takes the
best-scoring circle on a grid about the fitted centre. The caller keeps the outline's answer
unless the network prefers its own by a margin: the network places, matching still
identifies.

Two networks are shipped (``vision.placer_model``): the first (``ball_placer.npz``) labels a
circle ball by its centre alone, so a circle shrunk onto the lit panels of a shaded ball a
little off the centre looks as good to it as the true one; the default ``fit`` model
(``ball_placer_fit.npz``) labels a circle ball only when its radius is right too, and also
reads each circle against the transform's fit (``fit_features``: how far from its centre, the
ratio of the radii, its correlation and view), since how far a fit is off depends on them.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from biped_cli.assets import asset_path
from biped_cli.vision.ballmask import mapped

PLACER_FILE = "ball_placer.npz"  # the first model (centre-only labels)
PLACER_FILES = {"first": PLACER_FILE, "fit": "ball_placer_fit.npz"}  # vision.placer_model
_ANGLES = np.linspace(0.0, 2.0 * np.pi, 48, endpoint=False).astype(np.float32)
_COS, _SIN = np.cos(_ANGLES), np.sin(_ANGLES)
_RADII = np.array([0.6, 0.75, 0.9, 1.0, 1.1, 1.25, 1.4], np.float32)  # in circle radii
_QUANTILES = (0.1, 0.3, 0.5, 0.7, 0.9)
N_FEATURES = len(_QUANTILES) * (len(_RADII) + 3 + 2)
N_FIT = 4  # what a fit-aware placer adds (see fit_features)


@dataclass(frozen=True)
class Placer:
    """The network: standardisation, one tanh hidden layer, one logit out."""

    mean: np.ndarray
    scale: np.ndarray
    w1: np.ndarray
    b1: np.ndarray
    w2: np.ndarray
    b2: float

    @property
    def fit_aware(self) -> bool:
        """Whether the network also reads the circle against the transform's fit."""
        return len(self.mean) == N_FEATURES + N_FIT

    def score(self, x: np.ndarray) -> np.ndarray:
        """Logit (N,) that each circle of features x (N, N_FEATURES) is the ball's outline."""
        # float32 and OpenCV's gemm: ~1 600 circles a frame, and numpy's threaded BLAS costs
        # several times more than the product itself at this size on a loaded machine.
        f32 = lambda v: np.ascontiguousarray(v, np.float32)  # noqa: E731
        z = (f32(x).reshape(-1, len(self.mean)) - f32(self.mean)) / f32(self.scale)
        h = np.tanh(_product(z, f32(self.w1)) + f32(self.b1))
        return cv2.gemm(h, f32(self.w2).reshape(-1, 1), 1.0, None, 0.0)[:, 0] + self.b2

    def save(self, path: Path) -> None:
        """Write the weights as a .npz file."""
        np.savez(path, mean=self.mean, scale=self.scale, w1=self.w1, b1=self.b1, w2=self.w2,
                 b2=np.array([self.b2]))


def _product(z: np.ndarray, w: np.ndarray) -> np.ndarray:
    """z @ w by cv2.gemm, from 100 rows of z (where it hands the product to OpenBLAS) in
    blocks of ``_BLOCK`` rows, the last padded with zero rows: OpenBLAS splits a product over
    its threads only from about 170 such rows, and on a loaded machine a look then waits
    for a thread (median 7.9 ms a product of 533 circles, against 0.02 ms on one thread).
    Each row of the product is that row's own dot products, so the rows are as unblocked,
    bit for bit (checked on the walk's looks and the held-out ball set)."""
    if len(z) < 100:  # OpenCV's own product: as before
        return cv2.gemm(z, w, 1.0, None, 0.0)
    zp = np.concatenate([z, np.zeros((-len(z) % _BLOCK, z.shape[1]), np.float32)])
    return np.concatenate([cv2.gemm(zp[i:i + _BLOCK], w, 1.0, None, 0.0)
                           for i in range(0, len(zp), _BLOCK)])[:len(z)]


_BLOCK = 128  # rows of a product block (see _product)
_LOADED: dict[str, Placer] = {}  # read once per process: detect runs on every look


def load_placer(path: str | None = None) -> Placer | None:
    """The shipped placer (or one at path); None when the file is missing."""
    p = Path(path) if path else asset_path(PLACER_FILE)
    if str(p) not in _LOADED:
        if not p.exists():
            return None
        with np.load(p) as d:
            _LOADED[str(p)] = Placer(d["mean"], d["scale"], d["w1"], d["b1"], d["w2"],
                                     float(d["b2"][0]))
    return _LOADED[str(p)]


def maps(frame_bgr: np.ndarray, prob: np.ndarray, scale: float, origin) -> dict:
    """What the features sample, on the probability map's crop: the smoothed map (0-1) and
    the grey frame's derivatives there, in units of their median magnitude."""
    h, w = prob.shape
    x0, y0 = int(origin[0]), int(origin[1])
    crop = frame_bgr[y0:y0 + int(np.ceil(h / scale)) + 2, x0:x0 + int(np.ceil(w / scale)) + 2]
    gray = cv2.cvtColor(np.ascontiguousarray(crop[..., :3]), cv2.COLOR_BGR2GRAY)
    m = np.float32([[scale, 0, 0], [0, scale, 0]])
    g = cv2.warpAffine(gray, m, (w, h), flags=cv2.INTER_LINEAR,
                       borderMode=cv2.BORDER_REPLICATE).astype(np.float32)
    g = cv2.GaussianBlur(g, (0, 0), 1.0)
    gx, gy = cv2.Sobel(g, cv2.CV_32F, 1, 0), cv2.Sobel(g, cv2.CV_32F, 0, 1)
    med = float(np.median(np.hypot(gx, gy))) + 1.0
    p = cv2.GaussianBlur(prob.astype(np.float32), (0, 0), 1.0) / 255.0
    return dict(p=p, gx=gx / med, gy=gy / med, stack=np.dstack([p, gx / med, gy / med]))


def features(m: dict, centres, radii) -> np.ndarray:
    """(N, N_FEATURES) description of circles (centres (N, 2), radii (N,), map px)."""
    cs, rs = np.asarray(centres, np.float32).reshape(-1, 2), np.asarray(radii, np.float32)
    n, k, a = len(cs), len(_RADII), len(_ANGLES)
    ray = rs[:, None, None] * _RADII[None, :, None]
    mx = np.ascontiguousarray((cs[:, 0, None, None] + ray * _COS).reshape(n, -1))
    my = np.ascontiguousarray((cs[:, 1, None, None] + ray * _SIN).reshape(n, -1))
    at = cv2.remap(m["stack"], mx, my, cv2.INTER_LINEAR,
                   borderMode=cv2.BORDER_REPLICATE).reshape(n, k, a, 3)
    # Every row whose quantiles are taken, in the features' order, so that one sort serves
    # them all: the map at the seven radii, the grey edge across the rays at the middle three,
    # the two contrasts across the circle (the edge is read at radii 2-5 only).
    edge = np.abs(at[:, 2:6, :, 1] * _COS + at[:, 2:6, :, 2] * _SIN)
    rows = np.empty((n, k + 5, a), np.float32)
    rows[:, :k] = at[..., 0]
    rows[:, k:k + 3] = edge[:, :3]
    rows[:, k + 3] = rows[:, 2] - rows[:, 4]
    rows[:, k + 4] = edge[:, 1] - edge[:, 3]
    return _quantiles(rows).reshape(n, -1)


def fit_features(centres, radii, fit) -> np.ndarray:
    """(N, N_FIT) description of circles against the transform's fit = (centre, radius, ncc,
    view), map px: how far off its centre (in its radii), the log of the radii's ratio, the
    fit's correlation and whether a synthesised view verified. A fit correlating near
    ``trusted_ncc`` on the reference's side is seldom off; a synthesised view's often is."""
    cs, rs = np.asarray(centres, np.float32).reshape(-1, 2), np.asarray(radii, np.float32)
    c0, r0, ncc, view = fit
    off = np.hypot(cs[:, 0] - c0[0], cs[:, 1] - c0[1]) / r0
    n = len(cs)
    return np.column_stack([off, np.log(rs / r0), np.full(n, ncc), np.full(n, float(view > 0))])


def describe(placer: Placer, m: dict, centres, radii, fit=None) -> np.ndarray:
    """The features the placer reads: ``features``, with ``fit_features`` when it is fit-aware
    (fit: the transform's centre, radius, correlation and view, map px)."""
    x = features(m, centres, radii)
    return np.concatenate([x, fit_features(centres, radii, fit)], 1) if placer.fit_aware else x


def _quantiles(v: np.ndarray) -> np.ndarray:
    """``_QUANTILES`` of v over its last axis (as numpy's linear method), on a new last axis:
    one sort, then fixed interpolation (np.quantile is several times slower here)."""
    s = np.sort(v, axis=-1)
    pos = np.asarray(_QUANTILES) * (v.shape[-1] - 1)
    lo = np.floor(pos).astype(int)
    hi = np.minimum(lo + 1, v.shape[-1] - 1)
    return s[..., lo] * (1 - (pos - lo)) + s[..., hi] * (pos - lo)


def search(placer: Placer, m: dict, centre, radius: float, window: float = 0.8,
           radius_range=(0.85, 1.15), inside=None, fit=None):
    """The best-scoring circle (centre, radius, logit) within ``window`` radii of centre and
    radius_range of radius (map px), coarse then fine; every point of ``inside``
    (the matched points) within it. None when no circle holds them. fit: as for
    ``describe``."""
    best = None
    fit = (np.asarray(centre, np.float64), radius, 0.0, 0) if fit is None else fit
    for step, span, rel in ((0.1, window, np.geomspace(*radius_range, 5)),
                            (0.03, 0.12, np.array([0.96, 1.0, 1.04]))):
        c0, r0 = (np.asarray(centre, np.float64), radius) if best is None else best[:2]
        offs = np.arange(-span, span + 1e-9, step) * radius
        grid = np.stack(np.meshgrid(offs, offs), -1).reshape(-1, 2) + c0
        cs, rs = np.repeat(grid, len(rel), 0), np.tile(r0 * rel, len(grid))
        if inside is not None and len(inside):
            pts = np.asarray(inside, np.float64)
            reach = np.sqrt(((grid[:, None, :] - pts[None]) ** 2).sum(-1).max(axis=1))
            ok = np.repeat(reach, len(rel)) <= rs + 1.5
            if not ok.any():
                return None
            cs, rs = cs[ok], rs[ok]
        sc = placer.score(describe(placer, m, cs, rs, fit))
        i = int(np.argmax(sc))
        best = (cs[i], float(rs[i]), float(sc[i]))
    return best


def train(x: np.ndarray, y: np.ndarray, hidden: int = 24, epochs: int = 60,
          seed: int = 0) -> Placer:
    """Fit the network to features x (N, N_FEATURES) and labels y (N,) in {0, 1}: logistic
    loss, Adam, minibatches of 128, weight decay 1e-3, one seed."""
    rng = np.random.default_rng(seed)
    mean, scale = x.mean(0), x.std(0) + 1e-9
    z = (x - mean) / scale
    d = z.shape[1]
    params = [rng.normal(0, 1 / np.sqrt(d), (d, hidden)), np.zeros(hidden),
              rng.normal(0, 1 / np.sqrt(hidden), hidden), np.zeros(1)]
    m1 = [np.zeros_like(p) for p in params]
    m2 = [np.zeros_like(p) for p in params]
    t = 0
    for _ in range(epochs):
        order = rng.permutation(len(z))
        for b in range(0, len(z), 128):
            j = order[b:b + 128]
            h = np.tanh(z[j] @ params[0] + params[1])
            g = (1 / (1 + np.exp(-(h @ params[2] + params[3]))) - y[j]) / len(j)
            gh = np.outer(g, params[2]) * (1 - h * h)
            grads = (z[j].T @ gh + 1e-3 * params[0], gh.sum(0), h.T @ g + 1e-3 * params[2],
                     np.array([g.sum()]))
            t += 1
            for i, gi in enumerate(grads):  # Adam
                m1[i] = 0.9 * m1[i] + 0.1 * gi
                m2[i] = 0.999 * m2[i] + 0.001 * gi * gi
                params[i] = params[i] - 3e-3 * (m1[i] / (1 - 0.9 ** t)) / (
                    np.sqrt(m2[i] / (1 - 0.999 ** t)) + 1e-8)
    return Placer(mean, scale, params[0], params[1], params[2], float(params[3][0]))


def circle_maps(frame_bgr: np.ndarray, f: float, centre, radius: float, inside, got=None):
    """The probability map about a fitted ball (work px in, as ``ballmask``) and its
    features' maps: (maps, to_map, from_map, map px per work px), or None where the map
    cannot be learnt. got: ``ballmask.work_map`` of these, when the caller has it."""
    got = mapped(frame_bgr, f, centre, radius, inside, got)
    if got is None:
        return None
    prob, s, (x0, y0), to_map = got
    from_map = lambda p: (np.asarray(p, np.float64) / s + (x0, y0)) * f  # noqa: E731
    return maps(frame_bgr, prob, s, (x0, y0)), to_map, from_map, s / f


def replace_centre(placer: Placer, frame_bgr: np.ndarray, f: float, fitted, placed,
                   inside, window: float, margin: float, got=None, quality=(0.0, 0),
                   radius_range=(0.85, 1.15)):
    """The learned placer's circle (centre, radius, work px) when it scores ``margin`` logits
    above the circle already placed, else None.

    fitted and placed are (centre, radius) in work px: the transform's (the search window is
    about it, as in training) and the outline's; got as for ``circle_maps``; quality: the
    fit's correlation and view (a fit-aware placer reads them); radius_range: the radii
    searched, in the fitted radius (``vision.placer_min_radius`` sets its floor)."""
    got = circle_maps(frame_bgr, f, fitted[0], fitted[1], inside, got)
    if got is None:
        return None
    m, to_map, from_map, s = got
    fit = (to_map(fitted[0]), fitted[1] * s) + tuple(quality)
    best = search(placer, m, fit[0], fit[1], window, radius_range,
                  inside=None if inside is None else to_map(inside), fit=fit)
    if best is None:
        return None
    own = float(placer.score(describe(placer, m, to_map(placed[0])[None], [placed[1] * s],
                                      fit))[0])
    if best[2] - own < margin:
        return None
    return from_map(best[0]), best[1] / s
