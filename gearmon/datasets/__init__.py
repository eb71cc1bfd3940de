"""Training datasets: recipes, generation on many workers, the dataset directory, loading.

Owns the recipe format (:mod:`~gearmon.datasets.recipe`), the generation of a recipe's records
into shards, locally (joblib) or on a dask.distributed cluster
(:mod:`~gearmon.datasets.generate`), and the dataset directory's format and reader
(:mod:`~gearmon.datasets.store`), and datasets of measured records (the user's files and a labels
table, :mod:`~gearmon.datasets.measured`). Imports ``core``, ``simulator`` and the signal
reader of ``diagnostics`` (:mod:`gearmon.diagnostics.io`, for measured files), never the CLI;
the classifier builds on it.
"""

from __future__ import annotations

from gearmon.core.lazy import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "Recipe": "recipe",
        "load_recipe": "recipe",
        "available_recipes": "recipe",
        "find_recipe": "recipe",
        "Dataset": "store",
        "load": "store",
        "generate": "generate",
        "import_records": "measured",
    },
)
