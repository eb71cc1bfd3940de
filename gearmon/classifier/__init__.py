"""Crack-severity and bearing-defect classifiers trained on datasets, saved safely, applied.

Owns the model (:mod:`~gearmon.classifier.model`: the pipeline of crack features and boosted
trees, grouped cross-validation, skops model files with what they were trained on, prediction
per window) and the report of a training run (:mod:`~gearmon.classifier.report`). Imports
``core``, ``datasets`` and ``diagnostics``; never the CLI.
"""

from __future__ import annotations

from gearmon.core.lazy import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "train": "model",
        "save_model": "model",
        "load_model": "model",
        "predict_windows": "model",
        "TrainedModel": "model",
        "TrainingReport": "model",
        "ModelInfo": "model",
        "ModelError": "model",
    },
)
