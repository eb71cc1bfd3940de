"""A tiny recipe (0.05 s records on linear supports) the dataset tests generate quickly."""

from __future__ import annotations

from pathlib import Path

BASE = """\
base = "healthy"
[sensor]
sample_rate_hz = 20000
duration_s = 0.05
quantity = "acceleration"
noise_snr_db = 20.0
"""

RECIPE = """\
name = "tiny"
scenario = "tiny_base.toml"
seed = 3
shard_records = 4
[vary]
"operation.input_speed_rpm" = { uniform = [1200.0, 1800.0] }
"operation.load_torque_nm" = { uniform = [150.0, 350.0] }
"operation.initial_pinion_angle_deg" = { uniform = [0.0, 360.0] }
"load.kind" = "cosine"
"load.amplitude_nm" = { uniform = [0.0, 0.2], times = "operation.load_torque_nm" }
"load.frequency_hz" = { uniform = [5.0, 15.0] }
"crack[0].gear" = "pinion"
"crack[0].tooth" = { integers = [0, 35] }
"crack[0].angle_deg" = { uniform = [30.0, 60.0] }
[[stratum]]
name = "healthy"
n_records = 5
vary = { crack = [] }
[[stratum]]
name = "cracked"
n_records = 5
vary = { "crack[0].depth_percent" = { uniform = [5.0, 70.0] } }
"""


def write_recipe(directory: Path, recipe: str = RECIPE, base: str = BASE) -> Path:
    """The tiny recipe and its base scenario in ``directory``; the recipe's path."""
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "tiny_base.toml").write_text(base)
    path = directory / "tiny.toml"
    path.write_text(recipe)
    return path
