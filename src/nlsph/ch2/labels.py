"""Names shared by the chapter-2 runs and figures: AC paths and scheme equations."""

import math

PATHS = {"4h": lambda h: 4.0 * h, "sqrt_h": math.sqrt, "h2": lambda h: h * h}
PATH_LABELS = {"4h": r"$\delta = 4h$", "sqrt_h": r"$\delta = \sqrt{h}$", "h2": r"$\delta = h^2$"}
EQUATIONS = {("I", 1): "(2.10)", ("I", 2): "(2.12)", ("II", 1): "(2.21)", ("II", 2): "(2.23)"}
