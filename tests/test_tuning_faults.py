"""Faults during a search, made real: workers SIGKILLed (a process pool's, a Dask
``LocalCluster``'s, from inside and from outside), SIGTERM and SIGKILL of the main process, and
``--dask`` addresses that do not speak Dask."""

import dataclasses
import http.server
import importlib
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time

import numpy as np
import psutil
import pytest

from smclab.tuning import evaluate_batch, open_executor, pso
from smclab.tuning.evaluate import WorkersLost

BOX = ([-2.0, -2.0], [2.0, 2.0])


def main(argv):
    """The CLI, imported here only: workers unpickling :class:`KillAt` import this module, and
    should not import Drake for it."""
    from smclab.experiments.cli import main as cli_main

    return cli_main(argv)
SEARCH = {"seed": 3, "population": 6, "iterations": 4, "progress": False}


@dataclasses.dataclass(frozen=True)
class KillAt:
    """A bowl whose ``at``-th evaluation (counted over every process in ``counter``) SIGKILLs
    the process evaluating it; ``at=-1`` kills at every evaluation, ``0`` never."""

    counter: str
    at: int = 0

    def __call__(self, x):
        fd = os.open(self.counter, os.O_WRONLY | os.O_APPEND | os.O_CREAT)
        try:
            os.write(fd, b"x")
            count = os.lseek(fd, 0, os.SEEK_CUR)  # this evaluation's own number
        finally:
            os.close(fd)
        if self.at == -1 or count == self.at:
            os.kill(os.getpid(), signal.SIGKILL)
        time.sleep(0.01)
        return float(np.sum((np.asarray(x) - 0.25) ** 2))


@pytest.fixture(scope="module")
def undisturbed(tmp_path_factory):
    counter = tmp_path_factory.mktemp("serial") / "count"
    return pso.minimize(KillAt(str(counter)), BOX, **SEARCH).to_dict()


def test_a_worker_killed_mid_search_is_replaced(undisturbed, tmp_path):
    counter = tmp_path / "count"
    with open_executor(workers=2) as pool:
        result = pso.minimize(KillAt(str(counter), at=9), BOX, executor=pool, **SEARCH)
        assert pool.restarts == 1  # the broken pool was replaced once
    assert result.to_dict() == undisturbed
    assert counter.stat().st_size > 24  # the lost evaluations were run again


def test_workers_lost_beyond_the_retries_is_a_clear_error(tmp_path):
    with open_executor(workers=1) as pool:
        with pytest.raises(WorkersLost, match="lost 2 times in a row"):
            evaluate_batch(KillAt(str(tmp_path / "count"), at=-1), np.zeros((2, 2)), pool,
                           retries=1)


def test_a_dask_worker_killed_mid_search(undisturbed, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address="127.0.0.1:0",
                                  scheduler_kwargs={"dashboard": False}) as cluster, \
            distributed.Client(cluster) as client:
        before = set(client.run(os.getpid).values())
        result = pso.minimize(KillAt(str(tmp_path / "count"), at=9), BOX,
                              executor=client.get_executor(), **SEARCH)
        client.wait_for_workers(2, timeout=30)
        assert set(client.run(os.getpid).values()) != before  # one was killed and replaced
    assert result.to_dict() == undisturbed


TUNE = ["tune", "arm", "--controller", "rise", "--optimizer", "pso", "--population", "4",
        "--iterations", "4", "--duration", "1", "--seed", "5", "--quiet"]


def workers_of(process):
    """The pool's worker processes (spawned children, not the resource tracker)."""
    return [child for child in psutil.Process(process.pid).children()
            if "spawn_main" in " ".join(child.cmdline())]


def start_tune(tmp_path, workers=2, wait_checkpoint=True):
    checkpoint = tmp_path / "ck.json"
    process = subprocess.Popen(
        [sys.executable, "-m", "smclab.experiments.cli", *TUNE, "--workers", str(workers),
         "--checkpoint", str(checkpoint), "--out", str(tmp_path / "out")],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 90
    while not ((checkpoint.exists() or not wait_checkpoint)
               and len(workers_of(process)) == workers):
        assert process.poll() is None, process.stderr.read()
        assert time.monotonic() < deadline, "the search never reached its first checkpoint"
        time.sleep(0.02)
    return process, checkpoint


def test_the_cli_search_survives_a_worker_sigkilled_from_outside(tmp_path):
    process, checkpoint = start_tune(tmp_path)
    victim = workers_of(process)[0]
    victim.kill()
    assert json.loads(checkpoint.read_text())["state"]["iteration"] < 4  # mid-search
    out, err = process.communicate(timeout=120)
    assert process.returncode == 0 and err == "", err  # no traceback, no leaked-lock warning
    assert not victim.is_running()
    assert main(TUNE + ["--out", str(tmp_path / "undisturbed")]) == 0
    assert ((tmp_path / "out" / "result.json").read_text()
            == (tmp_path / "undisturbed" / "result.json").read_text())


def test_sigterm_ends_every_worker_and_keeps_the_checkpoint(tmp_path):
    process, checkpoint = start_tune(tmp_path)
    workers = workers_of(process)
    process.send_signal(signal.SIGTERM)
    out, err = process.communicate(timeout=30)
    assert process.returncode == 128 + signal.SIGTERM
    assert err.count("\n") == 1 and err.startswith("smclab: terminated; every worker stopped")
    assert "kept at iteration" in err and "leaked" not in err, err
    gone, alive = psutil.wait_procs(workers, timeout=5)
    assert alive == []
    state = json.loads(checkpoint.read_text())["state"]
    assert 1 <= state["iteration"] < 4
    assert not (tmp_path / "out" / "result.json").exists()


def test_workers_die_with_a_sigkilled_main_process(tmp_path):
    process, _ = start_tune(tmp_path, wait_checkpoint=False)
    workers = workers_of(process)
    process.kill()
    process.communicate()
    gone, alive = psutil.wait_procs(workers, timeout=10)
    assert alive == []


class _Silent:
    """A TCP listener that accepts and never says a word."""

    def __init__(self):
        self.socket = socket.create_server(("127.0.0.1", 0))
        self.address = f"tcp://127.0.0.1:{self.socket.getsockname()[1]}"

    def close(self):
        self.socket.close()


class _Http:
    """A real HTTP server on a thread."""

    def __init__(self):
        self.server = http.server.ThreadingHTTPServer(("127.0.0.1", 0),
                                                      http.server.SimpleHTTPRequestHandler)
        threading.Thread(target=self.server.serve_forever, daemon=True).start()
        self.address = f"tcp://127.0.0.1:{self.server.server_address[1]}"

    def close(self):
        self.server.shutdown()
        self.server.server_close()


@pytest.mark.parametrize("server", [_Silent, _Http])
def test_a_dask_address_that_is_not_dask_fails_in_seconds(server, tmp_path, capsys):
    pytest.importorskip("distributed")
    importlib.import_module("smclab.experiments.cli")  # Drake's import is not the timed part
    listener = server()
    try:
        start = time.perf_counter()
        status = main(["tune", "arm", "--controller", "rise", "--optimizer", "pso",
                       "--population", "2", "--iterations", "1", "--duration", "0.1",
                       "--quiet", "--dask", listener.address, "--out", str(tmp_path / "o")])
        elapsed = time.perf_counter() - start
    finally:
        listener.close()
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1, err
    assert "is not a Dask scheduler" in err and listener.address in err
    assert elapsed < 5.0
    assert list(tmp_path.iterdir()) == []
