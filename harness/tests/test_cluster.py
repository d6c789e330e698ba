"""A sweep on a real Dask cluster: a scheduler and two workers started as separate processes on
127.0.0.1 (``python -m distributed.cli.dask_scheduler`` / ``dask_worker``, what ``dask
scheduler`` and ``dask worker`` run). The .fmu reaches the workers as bytes and is cached per
worker by hash; a worker that cannot import the harness gives one clear error naming the fix.

Skipped, with the reason, when no local port can be had or the cluster does not come up.
"""

import importlib.util
import math
import os
import pathlib
import shutil
import socket
import subprocess
import sys
import threading
import time

import pytest
from conftest import TINY

from steering_harness import sweeps, worker
from steering_harness.design_spaces import RACK_RATIO, SBW_SPEED_LAW
from steering_harness.worker import BYTES_CACHE, content_hash

distributed = pytest.importorskip("distributed", reason="the cluster tests need the distributed package")

SRC = pathlib.Path(__file__).resolve().parents[1] / "src"
START_TIMEOUT = 60.0
"""Seconds the scheduler and workers get to come up, s."""
STOP_TIMEOUT = 10.0
"""Seconds a process gets to stop before it is killed, s."""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _environment(with_harness: bool, tmpdir: pathlib.Path) -> dict:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    if with_harness:
        env["PYTHONPATH"] = str(SRC)
    env["TMPDIR"] = str(tmpdir)
    return env


class Cluster:
    """Processes started here and only here; stop() ends each by its own pid."""

    def __init__(self, root: pathlib.Path) -> None:
        self.root, self.processes = root, []
        try:
            self.port = _free_port()
        except OSError as e:
            pytest.skip(f"no local TCP port for a Dask scheduler: {e}")
        self.address = f"tcp://127.0.0.1:{self.port}"
        self._start("scheduler", [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                  "--port", str(self.port), "--no-dashboard"], with_harness=True)

    def _start(self, name: str, command: list[str], *, with_harness: bool) -> pathlib.Path:
        tmpdir = self.root / name
        tmpdir.mkdir()
        log = open(tmpdir / "log.txt", "w")
        self.processes.append(subprocess.Popen(command, cwd=tmpdir, env=_environment(with_harness, tmpdir),
                                               stdout=log, stderr=subprocess.STDOUT))
        return tmpdir

    def add_worker(self, name: str, *, with_harness: bool = True) -> pathlib.Path:
        return self._start(name, [sys.executable, "-m", "distributed.cli.dask_worker", self.address, "--nthreads", "1",
                                  "--no-dashboard", "--no-nanny", "--name", name], with_harness=with_harness)

    def wait_for_workers(self, count: int) -> None:
        deadline = time.monotonic() + START_TIMEOUT
        while True:
            try:
                with distributed.Client(self.address, timeout="5s") as client:
                    client.wait_for_workers(count, timeout=max(1.0, deadline - time.monotonic()))
                    return
            except (OSError, TimeoutError, distributed.TimeoutError) as e:
                if time.monotonic() > deadline:
                    logs = {p.name: (p / "log.txt").read_text()[-800:] for p in self.root.iterdir()}
                    pytest.skip(f"the Dask cluster on {self.address} did not come up in {START_TIMEOUT:g} s ({e}): {logs}")
                time.sleep(0.5)

    def stop(self) -> None:
        for process in reversed(self.processes):
            process.terminate()
        for process in reversed(self.processes):
            try:
                process.wait(timeout=STOP_TIMEOUT)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    c = Cluster(tmp_path_factory.mktemp("cluster"))
    try:
        c.add_worker("worker-a")
        c.add_worker("worker-b")
        c.wait_for_workers(2)
        yield c
    finally:
        c.stop()


def test_a_sweep_runs_on_a_scheduler_and_two_worker_processes(cluster, fmu_path, tmp_path):
    # the .fmu lives where only the client looks: the workers get its bytes
    client_only = tmp_path / "client" / "SteeringSystem.fmu"
    client_only.parent.mkdir()
    shutil.copy(fmu_path, client_only)
    results = sweeps.run_sweep(client_only, out=tmp_path / "sweep", settings=TINY, periodicity_points=(),
                               phase_angles=[0.0, math.radians(90.0)], initial_angles=[math.radians(60.0)],
                               scheduler=cluster.address,
                               progress=False)
    assert results["run"]["executor"] == {"kind": "dask distributed", "scheduler": cluster.address, "workers": 2}
    assert results["run"]["computed"] == 2
    digest = content_hash(client_only.read_bytes())
    cached = [cluster.root / w / BYTES_CACHE / digest / "SteeringSystem.fmu" for w in ("worker-a", "worker-b")]
    assert any(p.is_file() for p in cached), "no worker cached the .fmu bytes under its TMPDIR"
    for row in results["points"]:
        assert 0.2 < row["indices"]["swept_sine.yaw_rate_gain"] < 0.4


def test_another_design_space_runs_on_the_cluster_too(cluster, fmu_path, tmp_path):
    """The variable-ratio rack's space: its preset, fixed parameter and constraint go with the tasks."""
    results = sweeps.run_sweep(fmu_path, space=RACK_RATIO, out=tmp_path / "sweep", settings=TINY,
                               grid={"gear.variableRatioStart": [1e-3], "gear.variableRatioEnd": [2e-3]},
                               scheduler=cluster.address, progress=False)
    assert results["run"]["executor"]["kind"] == "dask distributed"
    designs = {(r["ratio_start"], r["ratio_end"]): r for r in results["points"]}
    assert set(designs) == {(1.0, 2.0), (20.0, 50.0), (1.0, 50.0)}  # the grid, the baseline, its line
    assert results["run"]["computed"] == 3
    assert sorted(p.name.split("_")[0] for p in (tmp_path / "sweep" / "points").glob("*.json")) == \
        ["start1", "start1", "start20"]
    for row in designs.values():
        assert 0.2 < row["indices"]["swept_sine.yaw_rate_gain"] < 0.4


def test_the_steer_by_wire_law_runs_on_the_cluster_s_worker_processes(cluster, fmu_path, tmp_path):
    """The law's space: its preset's Integer and String parameters and the fixed architecture reach
    worker processes that only got the .fmu's bytes, and give the local pool's indices bit for bit."""
    law = {"ratio_low": [10.0], "ratio_high": [12.0, 14.0], "speed_low": [5.0], "speed_high": [20.0]}
    keywords = dict(space=SBW_SPEED_LAW, grid=law, reference=(10.0, 12.0, 5.0, 20.0), settings=TINY, progress=False)
    remote = sweeps.run_sweep(fmu_path, out=tmp_path / "remote", scheduler=cluster.address, **keywords)
    local = sweeps.run_sweep(fmu_path, out=tmp_path / "local", workers=2, **keywords)
    assert remote["run"]["executor"]["kind"] == "dask distributed" and remote["run"]["computed"] == 2
    assert [r["indices"] for r in remote["points"]] == [r["indices"] for r in local["points"]]
    gains = [r["indices"]["swept_sine.yaw_rate_gain"] for r in remote["points"]]
    assert gains[0] > gains[1]  # ratio 12 against 14 above the blend's end


def test_a_worker_without_the_harness_gives_one_error_naming_the_fix(cluster, fmu_path, tmp_path):
    probe = subprocess.run([sys.executable, "-c", "import importlib.util, sys; "
                            "sys.exit(importlib.util.find_spec('steering_harness') is not None)"],
                           env=_environment(False, tmp_path))
    if probe.returncode != 0:
        pytest.skip("steering_harness is installed in this Python, so no worker can lack it")
    cluster.add_worker("worker-bare", with_harness=False)
    cluster.wait_for_workers(3)
    with pytest.raises(ValueError) as raised:
        sweeps.run_sweep(fmu_path, out=tmp_path / "sweep", settings=TINY, periodicity_points=(), phase_angles=[0.0],
                         initial_angles=[math.radians(60.0)], scheduler=cluster.address, progress=False)
    message = str(raised.value)
    assert "steering_harness cannot be imported on worker tcp://127.0.0.1:" in message
    assert message.count("worker tcp://") == 1  # the bare one only, once
    assert message.endswith("install the harness on the scheduler and every worker: pip install ./harness")
    assert not (tmp_path / "sweep" / "points").exists() or not any((tmp_path / "sweep" / "points").iterdir())


def test_the_fmu_bytes_are_cached_by_hash_and_checked(fmu_path, tmp_path, monkeypatch):
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path))
    content = pathlib.Path(fmu_path).read_bytes()
    digest = content_hash(content)
    first = worker.model_from_bytes(content, digest)
    assert first.path == (tmp_path / BYTES_CACHE / digest / "SteeringSystem.fmu").resolve()
    assert worker.model_from_bytes(content, digest) is first  # opened once per process
    with pytest.raises(ValueError, match="do not hash to"):
        worker.model_from_bytes(content[:-1], "0" * 64)


def test_threads_of_one_worker_write_the_cached_fmu_at_once(fmu_path, tmp_path, monkeypatch):
    """The threads of one Dask worker share a process id: each must write a temporary file
    of its own before the rename (a shared name made one of them fail in CI)."""
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path))
    content = pathlib.Path(fmu_path).read_bytes()
    digest = content_hash(content)
    errors = []
    barrier = threading.Barrier(8)

    def write():
        barrier.wait()
        try:
            worker.model_from_bytes(content, digest)
        except Exception as error:  # collected and asserted below
            errors.append(error)

    threads = [threading.Thread(target=write) for _ in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert (tmp_path / BYTES_CACHE / digest / "SteeringSystem.fmu").read_bytes() == content
    assert not list((tmp_path / BYTES_CACHE / digest).glob(".*.tmp")), "no temporary file left"
