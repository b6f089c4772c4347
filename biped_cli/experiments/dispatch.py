"""Which run a request is: one joint (``experiments.single``) or every joint of both legs
(``experiments.hierarchy``). Callers ask here, so neither of the two imports the other's caller.
"""

from __future__ import annotations

from biped_cli.config import Config
from biped_cli.experiments.hierarchy import leg_order, run_all
from biped_cli.experiments.request import RunOutcome, RunRequest
from biped_cli.experiments.single import find_table, run_single, store_key
from biped_cli.learning.runner import Progress
from biped_cli.learning.store import LookupStore

ALL = "all"


def run(config: Config, req: RunRequest, progress: Progress | None = None) -> RunOutcome:
    """Run ``req``: ``--joint all`` trains hip, knee, ankle of both legs (thesis 9.3)."""
    if req.joint == ALL:
        return run_all(config, req, progress)
    return run_single(config, req, progress)


def has_table(config: Config, req: RunRequest) -> bool:
    """Whether the store holds every table an execution run of ``req`` would follow."""
    store = LookupStore(req.store)
    if req.joint != ALL:
        found = store.find(store_key(config, req.joint), req.table_strides, config.run.seed)
        return found is not None
    return all(
        store.find(store_key(config, joint, leg), req.table_strides,
                   config.run.seed) is not None
        for leg in leg_order(config)
        for joint in config.joints
    )


__all__ = ["find_table", "has_table", "run"]
