"""Configuration, parsed once: YAML and command-line values become one frozen ``Config``.

``schema`` (the dataclasses and their thesis defaults), ``physics``, ``vision`` and ``walk``
(their sections), ``ranges`` (a field's range in its metadata, one validator), ``limits``
(the bounds every run is held to), ``load`` (defaults < file < overrides, validated) and
``dump`` (commented YAML).
Imports only ``biped_cli.errors``; everything else in the package may import it.
"""

from biped_cli.config.dump import dump_yaml
from biped_cli.config.load import read_yaml, resolve, validate
from biped_cli.config.schema import (
    AGENT_VARIANTS,
    BACKENDS,
    LEGS,
    AgentConfig,
    Config,
    JointConfig,
    RunConfig,
    TaskConfig,
    final_goal,
    goal_at,
    to_dict,
)

__all__ = [
    "AGENT_VARIANTS", "BACKENDS", "LEGS", "AgentConfig", "Config", "JointConfig", "RunConfig",
    "TaskConfig", "dump_yaml", "final_goal", "goal_at", "read_yaml", "resolve", "to_dict",
    "validate",
]
