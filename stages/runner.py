"""How every stage starts: config in (params.yaml under DVC, or ``conf/`` composed by Hydra
when run by hand, with multirun), validated before any work; one-line errors, exit code 2.

    python -m stages.NAME --params params.yaml      # what dvc.yaml runs
    python -m stages.NAME task=push_button profile=smoke
    python -m stages.NAME -m task=box_lift,push_button   # -> artifacts/sweeps/NAME/<overrides>/
    python -m stages.generate_demos -m generate_demos.shard=0,1 generate_demos.num_shards=2
        # a sweep over shards only is one run split into jobs: it writes to artifacts/
"""

from __future__ import annotations

import itertools
import sys
from collections.abc import Callable
from pathlib import Path

from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.compose import compose, load_params
from pipeline.config.schema import RootConfig
from pipeline.config.validate import validate
from pipeline.errors import HoiforgeError
from pipeline.native_logs import quiet_native_logs
from pipeline.paths import CONF_DIR, resolve

StageFn = Callable[[RootConfig, ArtifactPaths], None]
# Keys that split one run into jobs: a multirun sweeping only these writes where a plain run
# writes (conf/config.yaml keeps them out of sweep folder names too).
SPLIT_KEYS = {"generate_demos.shard", "generate_demos.num_shards", "generate_demos.num_workers"}
HYDRA_FLAGS = (
    "-m",
    "--multirun",
    "--cfg",
    "--info",
    "--help",
    "-h",
    "--resolve",
    "-c",
    "--package",
    "-p",
)


def fail(message: str) -> None:
    print(f"error: {message}", file=sys.stderr)
    sys.exit(2)


def run_stage(name: str, fn: StageFn, argv: list[str] | None = None) -> None:
    """Entry point of ``python -m stages.<name>``."""
    argv = list(sys.argv[1:] if argv is None else argv)
    quiet_native_logs()
    try:
        if argv[:1] == ["--params"]:
            if len(argv) != 2:
                fail("usage: python -m stages.NAME --params params.yaml")
            params = Path(argv[1])
            cfg = validate(load_params(resolve(params)), source=str(params))
            fn(cfg, ArtifactPaths.from_config(cfg.artifacts_root, cfg.task.name))
            return
        _precheck(argv)
    except HoiforgeError as exc:
        fail(str(exc))
    _hydra_main(name, fn, argv)


def _precheck(argv: list[str]) -> None:
    """Compose and validate every job of the command line before Hydra starts any of them."""
    overrides = [a for a in argv if not a.startswith("-") and "=" in a]
    unknown = [a for a in argv if a.startswith("-") and a not in HYDRA_FLAGS]
    if unknown:
        raise HoiforgeError(f"command line: unknown option {unknown[0]} (Hydra overrides: KEY=VALUE)")
    if any(a in ("-m", "--multirun") for a in argv):
        jobs = _expand(overrides)
    else:
        jobs = [overrides]
    for job in jobs:
        cfg, choices = compose(job, return_choices=True)
        validate(cfg, source="conf/", choices=choices, overrides=job)


def _split_run(argv: list[str]) -> bool:
    """A multirun whose swept keys are all SPLIT_KEYS (e.g. shards on SLURM)."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    if not any(a in ("-m", "--multirun") for a in argv):
        return False
    overrides = [a for a in argv if not a.startswith("-") and "=" in a]
    swept = {
        ov.get_key_element() for ov in OverridesParser.create().parse_overrides(overrides) if ov.is_sweep_override()
    }
    return bool(swept) and swept <= SPLIT_KEYS


def _expand(overrides: list[str]) -> list[list[str]]:
    """The jobs of a basic-sweeper multirun (comma-separated values, cartesian product)."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    parsed = OverridesParser.create().parse_overrides(overrides)
    axes = []
    for ov in parsed:
        key = ov.get_key_element()
        values = (
            [str(v) for v in ov.sweep_string_iterator()] if ov.is_sweep_override() else [ov.get_value_element_as_str()]
        )
        axes.append([f"{key}={v}" for v in values])
    return [list(job) for job in itertools.product(*axes)] or [[]]


def _flags_first(argv: list[str]) -> list[str]:
    """Hydra's argparse wants its flags before the overrides (``-m`` may come anywhere)."""
    with_value = ("--cfg", "-c", "--package", "-p", "--info")
    flags, rest, i = [], [], 0
    while i < len(argv):
        a = argv[i]
        if a.startswith("-"):
            flags.append(a)
            if a in with_value and i + 1 < len(argv) and "=" not in argv[i + 1]:
                flags.append(argv[i + 1])
                i += 1
        else:
            rest.append(a)
        i += 1
    return flags + rest


def _hydra_main(name: str, fn: StageFn, argv: list[str]) -> None:
    import hydra
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode
    from omegaconf import DictConfig, OmegaConf

    split = _split_run(argv)

    @hydra.main(config_path=str(CONF_DIR), config_name="config", version_base=None)
    def _app(raw: DictConfig) -> None:
        hc = HydraConfig.get()
        plain = OmegaConf.create(OmegaConf.to_container(raw, resolve=True))
        choices = OmegaConf.to_container(hc.runtime.choices)
        try:
            cfg = validate(plain, "conf/", choices=choices, overrides=list(hc.overrides.task))
            sweep = hc.mode == RunMode.MULTIRUN and not split
            root = Path(hc.runtime.output_dir) if sweep else cfg.artifacts_root
            fn(cfg, ArtifactPaths.from_config(root, cfg.task.name))
        except HoiforgeError as exc:
            fail(str(exc))

    sys.argv = [f"stages.{name}", *_flags_first(argv), f"hydra.job.name={name}"]
    _app()
