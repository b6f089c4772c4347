"""A Ray cluster on the machine's own network address, as README "Running on a cluster" sets it up.

Off loopback, Ray 2.61 starts a head only with an authentication token. This test does what the
README says, on this machine's first non-loopback address (``hostname -I``): the head's
machine makes the token (``ray get-auth-token --generate``, into its ``~/.ray/auth_token``),
a worker node gets a copy in its own ``~/.ray/auth_token``, and the driver, with another home,
gets it through ``RAY_AUTH_TOKEN_PATH``. Each process has its own ``HOME``, as if on its own
machine; every connection goes to this machine's own address. It checks that the head refuses
to start without a token, that a driver without the token (or with a wrong one) is refused with
one line saying how to fix it, and that with the token a sweep runs on the worker node.
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from ray_cluster import kill_groups, wait_for_nodes

ROOT = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent

try:
    import ray  # noqa: F401

    SKIP = ""
except ImportError:
    SKIP = "the cluster extra is not installed (pip install -e '.[test,cluster]')"


def own_address() -> str | None:
    """This machine's first non-loopback IPv4 address, or None."""
    try:
        words = subprocess.run(["hostname", "-I"], capture_output=True, text=True,
                               timeout=10).stdout.split()
    except (OSError, subprocess.SubprocessError):
        return None
    v4 = [w for w in words if w.count(".") == 3 and not w.startswith("127.")]
    return v4[0] if v4 else None


ADDRESS = own_address()
if not SKIP and ADDRESS is None:
    SKIP = "this machine has no network address but loopback"


def _port(host: str) -> int:
    with socket.socket() as s:
        s.bind((host, 0))
        return s.getsockname()[1]


def _env(home: Path, **extra: str) -> dict[str, str]:
    """A machine of its own: its own HOME, no Ray address or token from this environment."""
    drop = {"RAY_ADDRESS", "RAY_AUTH_MODE", "RAY_AUTH_TOKEN", "RAY_AUTH_TOKEN_PATH"}
    base = {k: v for k, v in os.environ.items() if k not in drop}
    return {**base, "HOME": str(home), "PYTHONPATH": str(ROOT), **extra}


class Machines:
    """The head's, a worker's and the driver's homes, and the Ray nodes started from them."""

    def __init__(self, scratch: Path) -> None:
        self.scratch = scratch
        self.home = {m: scratch / m for m in ("head", "worker", "driver")}
        for home in self.home.values():
            home.mkdir()
        self.address = f"{ADDRESS}:{_port(ADDRESS)}"
        self.procs: list[subprocess.Popen] = []

    def ray(self, machine: str, *args: str, timeout: float = 60) -> subprocess.CompletedProcess:
        return subprocess.run([str(BIN / "ray"), *args], capture_output=True, text=True,
                              env=_env(self.home[machine]), timeout=timeout)

    def head_args(self) -> list[str]:
        return [str(BIN / "ray"), "start", "--head", f"--port={self.address.split(':')[1]}",
                f"--node-ip-address={ADDRESS}", "--num-cpus=0", "--include-dashboard=false",
                "--disable-usage-stats", f"--temp-dir={self.scratch / 'ray'}"]

    def start(self, machine: str, args: list[str]) -> None:
        """A node that runs until stopped (``--block``), in its own process group."""
        with open(self.scratch / f"{machine}.log", "w") as log:
            self.procs.append(subprocess.Popen(
                [*args, "--block"], stdout=log, stderr=subprocess.STDOUT, cwd=self.scratch,
                env=_env(self.home[machine]), start_new_session=True))

    def wait_for_nodes(self, n: int, timeout_s: float = 90) -> None:
        """Until the cluster has ``n`` live nodes."""
        wait_for_nodes(lambda: self.ray("head", "status", f"--address={self.address}",
                                        timeout=30).stdout, n, timeout_s, self.scratch)

    def stop(self) -> None:
        """Every node this test started, by its process group (never by name)."""
        kill_groups(self.procs)


def _reproduce(machines: Machines, results: Path, **env: str) -> subprocess.CompletedProcess:
    cmd = [sys.executable, "-m", "biped_cli", "reproduce", "--engine", "ray", "--address",
           machines.address, "--seeds", "1", "--backend", "grid", "--study", "thesis",
           "--workbooks", "none", "--no-report", "--results", str(results), "-q"]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=180,
                          env=_env(machines.home["driver"], **env))


def _biped_lines(err: str) -> list[str]:
    return [line for line in err.splitlines() if line.startswith("biped:")]


@pytest.mark.cluster
@pytest.mark.skipif(bool(SKIP), reason=SKIP or "-")
def test_a_token_cluster_on_the_machines_own_address(tmp_path):
    scratch = Path(tempfile.mkdtemp(prefix="rt", dir="/tmp"))  # Ray's sockets need short paths
    machines = Machines(scratch)
    try:
        refused = machines.ray("head", *machines.head_args()[1:])
        assert refused.returncode != 0
        assert "no authentication token was found" in refused.stdout + refused.stderr

        made = machines.ray("head", "get-auth-token", "--generate")
        assert made.returncode == 0, made.stderr
        token = machines.home["head"] / ".ray" / "auth_token"
        assert token.is_file() and len(token.read_text().strip()) >= 32
        (machines.home["worker"] / ".ray").mkdir()
        shutil.copy(token, machines.home["worker"] / ".ray" / "auth_token")  # "copy it over"
        driver_token = machines.home["driver"] / "cluster-token"
        shutil.copy(token, driver_token)

        machines.start("head", machines.head_args())
        machines.start("worker", [str(BIN / "ray"), "start", f"--address={machines.address}",
                                  f"--node-ip-address={ADDRESS}", "--num-cpus=2",
                                  "--disable-usage-stats"])
        machines.wait_for_nodes(2)

        for env in ({}, {"RAY_AUTH_TOKEN": "not-the-token"}):
            denied = _reproduce(machines, tmp_path / "denied", **env)
            assert denied.returncode == 2, denied.stderr
            (line,) = _biped_lines(denied.stderr)
            assert "cannot join the Ray cluster" in line and "AuthenticationError" in line
            assert "RAY_AUTH_TOKEN_PATH" in line and "ray get-auth-token" in line
            assert not list((tmp_path / "denied").glob("seed-*/*/run.json"))

        ran = _reproduce(machines, tmp_path / "ran", RAY_AUTH_TOKEN_PATH=str(driver_token))
        assert ran.returncode == 0, ran.stderr
        assert len(list((tmp_path / "ran").glob("seed-*/*/run.json"))) == 36
    finally:
        machines.stop()
        shutil.rmtree(scratch, ignore_errors=True)
