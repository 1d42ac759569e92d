"""The fixed-point hardware layer: chip profiles, trained experts compiled for one."""
import pathlib
import re

from ._neuroshard import hw as _hw
from ._neuroshard.hw import (
    HardwareReport,
    ResourceProfile,
    builtin_profile,
    builtin_profile_directory,
    load_profile,
    measure_queries,
)
from ._neuroshard import DataError
from ._neuroshard.ensemble import load_expert

__all__ = [
    "HardwareReport",
    "ResourceProfile",
    "builtin_profile",
    "builtin_profile_directory",
    "compile",
    "load_profile",
    "measure_queries",
]

_EXPERT_FILE = re.compile(r"expert-\d{4}\.nsx")


def compile(experts, config, profile="loihi1", weight_bits=8, thresholds="cluster", placement="greedy"):
    """Maps, quantises and allocates trained experts on a chip profile; returns a HardwareReport.

    experts: a list of ExpertModel, or a folder of trained experts (expert-NNNN.nsx, as the
    pipeline's train stage writes them), made with `config` (an ExpertConfig, or a
    ProtocolConfig whose expert it is). profile: a built-in name ('loihi1', 'loihi2') or a
    profile file. report.to_dict() is the command line's hardware_report.json.
    """
    expert_config = getattr(config, "expert", config)
    if isinstance(experts, (str, pathlib.Path)):
        folder = pathlib.Path(experts)
        if not folder.is_dir():
            raise DataError(f"{folder}: not a folder of trained experts")
        files = sorted(p for p in folder.iterdir() if p.is_file() and _EXPERT_FILE.fullmatch(p.name))
        if not files:
            raise DataError(f"{folder}: holds no trained expert (expert-NNNN.nsx)")
        experts = [load_expert(str(f), expert_config.training_hash()) for f in files]
    return _hw.compile(list(experts), expert_config, str(profile), weight_bits, thresholds, placement)

