"""A Ray cluster on this machine for the cluster test and benchmark: a head with no CPUs for
tasks and worker nodes in their own mount namespace, where a folder of the driver's is an empty
tmpfs (so a task writing there would write into the void). Every address is on 127.0.0.1.

Ray 2.61 starts even a loopback head only with an authentication token: the cluster makes
one (``ray get-auth-token --generate``, in its scratch folder) and its nodes and the driver
read it through ``RAY_AUTH_TOKEN_PATH`` (``Cluster.env``).
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent
# Ray rewrites 127.0.0.1 to the machine's outward address unless told this; see ray_node.py
LOOPBACK = {"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0"}
# the head notices a killed node within a few seconds instead of Ray's default half minute
FAST_HEALTH = {"RAY_health_check_period_ms": "1000", "RAY_health_check_failure_threshold": "3"}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def env(**extra: str) -> dict[str, str]:
    """This environment without RAY_ADDRESS, kept to loopback, importing this checkout."""
    base = {k: v for k, v in os.environ.items() if k != "RAY_ADDRESS"}
    return {**base, **LOOPBACK, "PYTHONPATH": str(ROOT), **extra}


def make_token(home: Path) -> Path:
    """A new cluster token, made by Ray in ``home``/.ray/auth_token; its path."""
    home.mkdir(parents=True, exist_ok=True)
    subprocess.run([str(BIN / "ray"), "get-auth-token", "--generate"], check=True,
                   capture_output=True, env={**env(), "HOME": str(home)}, timeout=60)
    return home / ".ray" / "auth_token"


def wait_for_nodes(status, n: int, timeout_s: float, logs: Path) -> None:
    """Until ``status()`` (``ray status``'s output) lists ``n`` active nodes."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if status().split("Active:")[-1].split("Pending:")[0].count("node_") == n:
            return
        time.sleep(0.5)
    raise AssertionError(f"the cluster never had {n} nodes; logs in {logs}")


def kill_groups(procs: list[subprocess.Popen]) -> None:
    """Kill each started process's group (never by name) and reap it."""
    for proc in procs:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait(timeout=10)


class Cluster:
    """A head with no CPUs for tasks and worker nodes that cannot see ``hidden``'s contents."""

    def __init__(self, hidden: Path, scratch: Path, cpus: int = 2) -> None:
        self.hidden, self.scratch, self.cpus = hidden, scratch, cpus
        self.address = f"127.0.0.1:{_free_port()}"
        self.procs: list[subprocess.Popen] = []
        self.token = make_token(scratch / "home")
        self.head = self._start(
            [str(BIN / "ray"), "start", "--head", f"--port={self.address.split(':')[1]}",
             "--node-ip-address=127.0.0.1", "--num-cpus=0", "--include-dashboard=false",
             "--disable-usage-stats", f"--temp-dir={scratch}", "--block"],
            "head", FAST_HEALTH,
        )  # fmt: skip
        self.worker = self.start_worker()

    def env(self, **extra: str) -> dict[str, str]:
        """``env()`` with this cluster's token: for its nodes and for a driver that joins it."""
        return env(RAY_AUTH_TOKEN_PATH=str(self.token), **extra)

    def _start(self, cmd: list[str], name: str, extra: dict | None = None) -> subprocess.Popen:
        with open(self.scratch / f"{name}-{len(self.procs)}.log", "w") as log:
            proc = subprocess.Popen(
                cmd, stdout=log, stderr=subprocess.STDOUT, env=self.env(**(extra or {})),
                cwd=self.scratch, start_new_session=True,  # one process group to kill
            )  # fmt: skip
        self.procs.append(proc)
        return proc

    def start_worker(self) -> subprocess.Popen:
        """A worker node with ``cpus`` CPUs, in a mount namespace where ``hidden`` is a tmpfs."""
        start = (
            f"mount -t tmpfs tmpfs {self.hidden} && [ ! -e {self.hidden}/marker ] && exec "
            f"{sys.executable} {ROOT / 'tests' / 'ray_node.py'} start --address={self.address} "
            f"--node-ip-address=127.0.0.1 --num-cpus={self.cpus} --disable-usage-stats --block"
        )
        self.worker = self._start(["unshare", "--mount", "bash", "-c", start], "worker")
        return self.worker

    def wait_for_nodes(self, n: int, timeout_s: float = 60) -> None:
        """Until the cluster has ``n`` live nodes."""
        wait_for_nodes(lambda: subprocess.run(
            [str(BIN / "ray"), "status", f"--address={self.address}"],
            capture_output=True, text=True, env=self.env(), timeout=30,
        ).stdout, n, timeout_s, self.scratch)

    def kill_worker(self) -> None:
        """The worker node and everything it started, at once (a machine lost)."""
        os.killpg(self.worker.pid, signal.SIGKILL)
        self.worker.wait(timeout=10)

    def stop(self) -> None:
        """Every process this cluster started (by process group, never by name)."""
        kill_groups(self.procs)
