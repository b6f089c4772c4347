"""What a lookup store's birth costs: the first save into a new store against a later save.

    python benchmarks/store_birth.py [--stores 50]

The first save builds the store under a temporary name (schema and marks in one transaction,
no journal) and links it into place; a later save is one transaction into the existing file.
Prints the median and the slowest of each, in milliseconds, with the table saved (21 x 2).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from biped_cli.learning.lookup import from_learning
from biped_cli.learning.store import Key, LookupStore


def main() -> None:
    """Time ``--stores`` births and as many later saves; print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stores", type=int, default=50)
    n = parser.parse_args().stores
    q = np.arange(42, dtype=float).reshape(21, 2)
    table = from_learning(q, {s: s + 1 for s in range(20)}, np.linspace(-45, 45, 21))
    key = Key("default", "hip", "left", "bench")
    first, later = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(n):
            store = LookupStore(Path(tmp) / f"s{i}.sqlite")
            t0 = time.perf_counter()
            store.save(key, 3, table, 0, "r")
            first.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            store.save(key, 3, table, 1, "r")
            later.append(time.perf_counter() - t0)
    for name, times in (("first save (birth)", first), ("later save", later)):
        print(f"{name:19s} median {1e3 * statistics.median(times):7.2f} ms, slowest "
              f"{1e3 * max(times):7.2f} ms over {n} stores")


if __name__ == "__main__":
    main()
