"""The picture of a joint's grid state, for ``render_mode="rgb_array"`` without a simulator.

The joint is a link swinging about its pivot at the current grid angle (0 deg: straight down,
positive: forward, to the right), with the grid's first and last angles as thin lines; below
it, one cell per grid state, the current one filled, the goal outlined.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

WIDTH, HEIGHT = 320, 240
_INK, _FAINT, _NOW, _GOAL = (40, 40, 40), (190, 190, 190), (31, 119, 180), (44, 160, 44)


def _link_end(pivot: tuple[int, int], angle_deg: float, length: int) -> tuple[int, int]:
    a = math.radians(angle_deg)
    return int(round(pivot[0] + length * math.sin(a))), int(round(pivot[1] + length * math.cos(a)))


def grid_picture(grid_deg: np.ndarray, state: int, goal: int) -> np.ndarray:
    """An RGB image (HEIGHT, WIDTH, 3) of a joint at ``grid_deg[state]`` heading for ``goal``."""
    image = np.full((HEIGHT, WIDTH, 3), 255, np.uint8)
    pivot, length = (WIDTH // 2, 30), 120
    for deg in (grid_deg[0], grid_deg[goal]):
        cv2.line(image, pivot, _link_end(pivot, float(deg), length), _FAINT, 1, cv2.LINE_AA)
    end = _link_end(pivot, float(grid_deg[state]), length)
    cv2.line(image, pivot, end, _NOW, 6, cv2.LINE_AA)
    cv2.circle(image, pivot, 7, _INK, -1, cv2.LINE_AA)
    n = len(grid_deg)
    cell = (WIDTH - 20) / n
    top = HEIGHT - 40
    for i in range(n):
        x0, x1 = int(10 + i * cell), int(10 + (i + 1) * cell) - 2
        if i == state:
            cv2.rectangle(image, (x0, top), (x1, top + 16), _NOW, -1)
        cv2.rectangle(image, (x0, top), (x1, top + 16), _GOAL if i == goal else _INK,
                      2 if i == goal else 1)
    label = f"state {state}/{n - 1}  {grid_deg[state]:+.1f} deg  goal {goal}"
    cv2.putText(image, label, (10, HEIGHT - 10), cv2.FONT_HERSHEY_SIMPLEX, 0.45, _INK, 1,
                cv2.LINE_AA)
    return image
