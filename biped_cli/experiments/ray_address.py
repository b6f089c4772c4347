"""A Ray cluster's address, checked and probed before Ray is asked to join it.

Ray answers a closed port, an HTTP server, a black hole and a ``ray://`` client address alike
(with advice about token authentication), and names a ``RAY_ADDRESS`` it was given as "None".
So the address is named and parsed first (``HOST:PORT``, the port in 1..65535), then probed:
nothing listening, no answer within the timeout, a host that does not resolve, and a server
that answers but not as a Ray cluster (gRPC over HTTP/2) each get their own line.
"""

from __future__ import annotations

import os
import socket

from biped_cli.experiments.sweep import SweepError

PROBE_TIMEOUT_S = 3.0
_H2_PREFACE = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + b"\x00\x00\x00\x04\x00\x00\x00\x00\x00"
_LOCAL = ("auto", "local")  # Ray's own words for a cluster started on this machine


def named(address: str | None) -> tuple[str | None, str]:
    """(the address to join, where it came from): ``--address``, else ``RAY_ADDRESS``."""
    if address:
        return address, "--address"
    env = os.environ.get("RAY_ADDRESS")
    return (env, "RAY_ADDRESS") if env else (None, "")


def parse(address: str, source: str) -> tuple[str, int]:
    """(host, port) of ``HOST:PORT``; SweepError naming the address and its source if not."""
    if address.startswith("ray://"):
        raise SweepError(f"{source} {address!r} is a Ray Client address; biped joins a "
                         "cluster's head directly: pass its HOST:PORT (usually port 6379)")
    host, sep, port = address.rpartition(":")
    host = host.strip("[]")  # [::1]:6379
    if not sep or not host or not port.isdigit():
        raise SweepError(f"{source} {address!r} is not HOST:PORT (e.g. 10.0.0.5:6379)")
    if not 1 <= int(port) <= 65535:
        raise SweepError(f"{source} {address!r}: port {port} is not in 1..65535")
    return host, int(port)


def probe(host: str, port: int, source: str) -> None:
    """Connect to ``host:port`` and check that it speaks HTTP/2, as a Ray cluster's head does."""
    where = f"{host}:{port} ({source})"
    try:
        with socket.create_connection((host, port), timeout=PROBE_TIMEOUT_S) as sock:
            sock.sendall(_H2_PREFACE)
            reply = sock.recv(64)
    except socket.gaierror:
        raise SweepError(f"cannot resolve the host of {where}; check the address") from None
    except ConnectionRefusedError:
        raise SweepError(f"nothing answers at {where}: connection refused; start the cluster "
                         "(`ray start --head`) or pass another --address") from None
    except TimeoutError:
        raise SweepError(f"nothing answers at {where} within {PROBE_TIMEOUT_S:g} s; check "
                         "the address and the firewall") from None
    except OSError as exc:
        raise SweepError(f"cannot reach {where}: {exc.strerror or exc}") from None
    if reply[:1] == b"\x15":  # a TLS alert: a cluster with RAY_USE_TLS; Ray checks the rest
        return
    if reply.lstrip().startswith((b"HTTP/", b"<")):  # a status line, or an HTML error page
        raise SweepError(f"{where} answers, but as a web server, not a Ray cluster; pass the "
                         "cluster head's address (usually port 6379)")
    if len(reply) < 9 or reply[3] != 0x04:  # an HTTP/2 server's first frame is SETTINGS
        raise SweepError(f"{where} answers, but not as a Ray cluster; pass the cluster "
                         "head's address (usually port 6379)")


def checked(address: str | None) -> tuple[str | None, str]:
    """The address to join (None: a new local Ray) and its name for messages, probed."""
    address, source = named(address)
    if address is None or address in _LOCAL:
        return address, "a local Ray" if address is None else f"{source} {address!r}"
    host, port = parse(address, source)
    probe(host, port, source)
    return address, f"{host}:{port} ({source})"
