"""Study results: incremental parts on disk and the labelled xarray result.

While a study runs, every finished batch of points is written atomically as
one part file in ``RESULTS.parts/``, next to a manifest holding the study's
fingerprint.  Running the same study again skips the batches that have a
part; a different study refuses to mix its results in.  When every batch is
done the parts are assembled into one netCDF file (xarray, h5netcdf) with
one coordinate per parameter and one variable per metric, units as
attributes, and the parts are removed.
"""

from __future__ import annotations

import io
import json
import shutil
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import xarray as xr

from ..errors import ResultsError
from ..io import atomic_write_bytes, atomic_write_text
from .evaluate import BatchResult
from .protocol import StudyLike

__all__ = ["PartStore", "ResultsError", "assemble", "write_dataset"]


class PartStore:
    """Finished batches of one study, kept until the study completes."""

    def __init__(self, output: str | Path, study: StudyLike) -> None:
        self.output = Path(output)
        self.directory = self.output.with_name(self.output.name + ".parts")
        self.study = study
        manifest = self.directory / "manifest.json"
        fingerprint = study.fingerprint()
        if manifest.exists():
            recorded = json.loads(manifest.read_text()).get("fingerprint")
            if recorded != fingerprint:
                raise ResultsError(
                    f"{self.directory} holds parts of a different study (fingerprint "
                    f"{recorded}, this one {fingerprint}); delete it or choose another -o")
        else:
            atomic_write_text(manifest, json.dumps({"fingerprint": fingerprint,
                                                    "batches": len(study.batches())}))

    def _part(self, index: int) -> Path:
        return self.directory / f"batch-{index:06d}.npz"

    def completed(self) -> dict[int, BatchResult]:
        """Batches already on disk."""
        out = {}
        for index in range(len(self.study.batches())):
            path = self._part(index)
            if path.exists():
                with np.load(path, allow_pickle=False) as data:
                    values = {k[2:]: data[k] for k in data.files if k.startswith("v:")}
                    out[index] = BatchResult(values, data["error"].astype(object))
        return out

    def write(self, index: int, result: BatchResult) -> None:
        buffer = io.BytesIO()
        arrays: dict[str, Any] = {f"v:{k}": v for k, v in result.values.items()}
        np.savez(buffer, error=result.error.astype(str), **arrays)
        atomic_write_bytes(self._part(index), buffer.getvalue())

    def remove(self) -> None:
        shutil.rmtree(self.directory, ignore_errors=True)


def assemble(study: StudyLike, results: Mapping[int, BatchResult]) -> xr.Dataset:
    """The labelled result of every point, in point order."""
    ordered = [results[i] for i in range(len(study.batches()))]
    coords: dict = {"point": np.arange(len(study))}
    for k, parameter in enumerate(study.parameters):
        coords[parameter.name] = ("point", study.design[:, k],
                                  {"units": parameter.units, "path": parameter.path,
                                   "mode": parameter.mode})
    data_vars: dict[str, Any] = {}
    for metric in study.metrics:
        for var in metric.variables():
            for dim in var.dims:
                coords[dim] = (dim, np.asarray(var.coords[dim]))
            values = np.concatenate([r.values[var.name] for r in ordered])
            data_vars[var.name] = (("point", *var.dims), values,
                                   {"units": var.units, "description": var.description,
                                    "metric": metric.kind})
    errors = np.concatenate([r.error for r in ordered]).astype(str)
    data_vars["error"] = ("point", errors, {"description": "why a point failed ('' if not)"})
    attrs = {"title": study.title, "model": study.model.source, "sampling": study.sampling,
             "fingerprint": study.fingerprint(), "points": len(study),
             "failed_points": int((errors != "").sum()),
             "grid_shape": np.array(study.grid_shape, dtype=int),
             "parameters": [p.name for p in study.parameters]}
    return xr.Dataset(data_vars, coords, attrs)


def write_dataset(dataset: xr.Dataset, path: str | Path) -> None:
    """Write a result as netCDF, atomically."""
    atomic_write_bytes(path, bytes(dataset.to_netcdf(engine="h5netcdf")))
