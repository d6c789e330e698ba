"""What a sweep's worker runs: one point's three manoeuvres, with the FMU opened once per worker.

:func:`run_point` is the function the local pool and the Dask workers call. The FMU comes
either as a path (the local pool: the processes share the disk) or as the .fmu's bytes
(a Dask cluster: the client scatters them once to every worker, no shared path needed).
Bytes are written once per worker process into a temporary directory named by their
SHA-256 (:func:`model_from_bytes`), and every model is opened once per process and reused
for every manoeuvre of every point, so a worker extracts the FMU once, not per manoeuvre.

This module and everything below it must be importable on every worker: install the harness
there (``pip install ./harness``); :mod:`steering_harness.sweeps` checks that up front.
"""

from __future__ import annotations

import functools
import hashlib
import math
import os
import pathlib
import socket
import tempfile
import time as wallclock
import zipfile
from typing import Mapping

from .fmu import MODEL_IDENTIFIER, SteeringModel
from .manoeuvres import constant_radius, steer_release, swept_sine
from .vehicle import Vehicle

MANOEUVRES = {"swept_sine": swept_sine, "constant_radius": constant_radius, "steer_release": steer_release}
"""The study's three manoeuvres, in the order a point runs them."""

BYTES_CACHE = "steering_harness-fmu"
"""Directory under the worker's temporary directory that keeps .fmu files by SHA-256."""


def content_hash(content: bytes) -> str:
    """SHA-256 (hex) of an .fmu's bytes."""
    return hashlib.sha256(content).hexdigest()


@functools.lru_cache(maxsize=8)
def _model_at(path: str, modified_ns: int, size: int) -> SteeringModel:
    return SteeringModel(path)


def model_at_path(fmu_path) -> SteeringModel:
    """The model of the .fmu at ``fmu_path``, opened once per process (again if the file changes)."""
    path = pathlib.Path(fmu_path).resolve()
    if not path.is_file():
        return SteeringModel(path)  # raises the error that names fmu_path
    stat = path.stat()
    return _model_at(str(path), stat.st_mtime_ns, stat.st_size)


def model_from_bytes(content: bytes, digest: str) -> SteeringModel:
    """The model of an .fmu sent as bytes, written once per worker into ``<tmp>/BYTES_CACHE/<digest>/``.

    Raises ValueError if the bytes do not hash to ``digest`` (a corrupted transfer).
    """
    directory = pathlib.Path(tempfile.gettempdir()) / BYTES_CACHE / digest
    path = directory / f"{MODEL_IDENTIFIER}.fmu"
    if not path.is_file():
        if content_hash(content) != digest:
            raise ValueError(f"the .fmu bytes received on {socket.gethostname()} do not hash to {digest}")
        directory.mkdir(parents=True, exist_ok=True)
        # A temporary file of its own for every writer (threads of one worker share a pid),
        # then an atomic rename: another writer may put the same bytes there first.
        handle, temporary = tempfile.mkstemp(dir=directory, prefix=".", suffix=".tmp")
        with os.fdopen(handle, "wb") as file:
            file.write(content)
        os.replace(temporary, path)
    return model_at_path(path)


@functools.lru_cache(maxsize=8)
def _fingerprint(path: str, modified_ns: int, size: int) -> tuple[str, str]:
    model = _model_at(path, modified_ns, size)
    with zipfile.ZipFile(path) as archive:
        digest = hashlib.sha256(archive.read(model.binary_path())).hexdigest()
    return model.description.guid, digest


def fmu_fingerprint(fmu_path) -> dict[str, str]:
    """The FMU's GUID and the SHA-256 of its binary for this platform."""
    path = pathlib.Path(fmu_path).resolve()
    if not path.is_file():
        SteeringModel(path)  # raises the error that names fmu_path
    stat = path.stat()
    guid, digest = _fingerprint(str(path), stat.st_mtime_ns, stat.st_size)
    return {"guid": guid, "binary_sha256": digest}


def call_keywords(keywords: Mapping) -> dict:
    """Task settings back to call arguments (JSON lists to tuples)."""
    return {k: (tuple(v) if isinstance(v, list) else v) for k, v in keywords.items()}


def _finite_or_none(value):
    return value if isinstance(value, (int, float)) and math.isfinite(value) else None


def run_point(task: Mapping, content_digest: str | None = None, content: bytes | None = None) -> dict:
    """Runs the three manoeuvres of one task; returns its indices by manoeuvre and the wall times.

    The FMU is ``content`` (its bytes, with their SHA-256 ``content_digest``) if given, else
    the file at the task's ``fmu_path``. Refuses to run if that FMU is not the one the task
    was made for.
    """
    model = model_from_bytes(content, content_digest) if content is not None else model_at_path(task["fmu_path"])
    found = fmu_fingerprint(model.path)
    if found != dict(task["fmu"]):
        where = "the .fmu bytes sent" if content is not None else f"fmu_path = '{task['fmu_path']}'"
        raise ValueError(f"{where} on {socket.gethostname()} is not the FMU of the task: "
                         f"fingerprint {found} instead of {dict(task['fmu'])}")
    vehicle = Vehicle(**task["vehicle"])
    indices, wall = {}, {}
    for name, function in MANOEUVRES.items():
        began = wallclock.perf_counter()
        _, record = function(model, vehicle=vehicle, steering_parameters=task["steering_parameters"],
                             progress=False, **call_keywords(task["manoeuvres"][name]))
        wall[name] = wallclock.perf_counter() - began
        indices[name] = {index: _finite_or_none(float(value)) for index, value, _, _ in record.rows()}
    return {"indices": indices, "wall_time_s": wall, "worker": f"{socket.gethostname()}:{os.getpid()}"}
