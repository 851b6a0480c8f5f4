"""Policies the evaluation harness can roll out: a small Protocol and a registry (modelled on
``pipeline/hoi/text.py``), imports of heavy libraries deferred to the policy that needs them.

- ``replay``: plays back generate_demos' recorded hybrid actions of trial ``i`` in episode
  ``i`` (the harness check: its success rate must equal the generation success of those trials).
- ``act``, ``diffusion``, ``flow``, ``groot``: a LeRobot ``pretrained_model/`` folder
  (``evaluate.checkpoint``, by default what train_policy wrote), loaded with its processors by
  ``pipeline.policy.runtime.load_policy`` and queried through ``select_action`` on a LeRobot
  batch (docs/policy.md).

Another policy plugs in through :func:`register_policy`.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Protocol

import numpy as np

from pipeline.artifacts.errors import ArtifactError, display_path, require_dir
from pipeline.errors import ConfigError
from pipeline.robot.action import ACTION_DIM

STATE_KEY, IMAGE_PREFIX, TASK_KEY = "observation.state", "observation.images.", "task"
EXECUTION_MODES = ("receding", "ensemble")
# The hybrid action's walk command and grasp signals (pipeline/robot/action.py).
WALK, GRASP = slice(17, 20), slice(21, 23)


class Policy(Protocol):
    """What the harness queries once per dataset step.

    ``cameras``: the images it needs, ``{camera: (height, width)}`` (rendered for it only).
    """

    cameras: dict[str, tuple[int, int]]

    def reset(self, episode: int, seed: int) -> None:
        """Start of episode ``episode`` (reset with ``seed``)."""
        ...

    def select_action(self, obs: dict) -> np.ndarray | None:
        """``obs``: ``observation.state`` [70] float32, ``observation.images.<cam>`` [H, W, 3]
        uint8, ``task`` (the prompt). Returns the [23] hybrid action, or None to stand with the
        upper body where it was commanded last."""
        ...

    def describe(self) -> dict:
        """What eval_info.json records about the policy."""
        ...


class ReplayPolicy:
    """Trial ``i``'s recorded actions (generate_demos/trials), one per dataset step, then the
    last one with the walk command zeroed; a trial without a recording (rejected) stands."""

    def __init__(self, trials: Path, episodes: range):
        from pipeline.generate.run import trial_json

        self.cameras: dict[str, tuple[int, int]] = {}
        self.trials = require_dir(trials, "generate_demos trials (run generate_demos)")
        for i in episodes:  # an episode past the trials generation ran has nothing to compare with
            if not trial_json(self.trials, i).exists():
                raise ArtifactError(trial_json(self.trials, i), f"generate_demos did not run trial {i} "
                                    f"(evaluate.episodes reaches past its trials)")  # fmt: skip
        self.actions: np.ndarray | None = None
        self.k = 0

    def reset(self, episode: int, seed: int) -> None:
        from pipeline.artifacts.mcap_episode import read_episode
        from pipeline.generate.run import trial_mcap
        from pipeline.sim.recorder import ACTION

        path = trial_mcap(self.trials, episode)
        self.actions, self.k = None, 0
        if not path.exists():  # rejected, its episode not kept
            return
        ep = read_episode(path)
        if ep.meta.seed != seed:
            raise ArtifactError(path, f"recorded with seed {ep.meta.seed}, episode {episode} resets with {seed}")
        if ACTION not in ep.streams:
            raise ArtifactError(path, f"no {ACTION} stream")
        self.actions = np.asarray(ep.streams[ACTION].data, dtype=np.float64)

    def select_action(self, obs: dict) -> np.ndarray | None:
        if self.actions is None:
            return None
        if self.k < len(self.actions):
            self.k += 1
            return self.actions[self.k - 1]
        hold = self.actions[-1].copy()
        hold[17:20] = 0.0  # walk command off: stand where the replay ended
        return hold

    def describe(self) -> dict:
        return {"type": "replay", "source": "generate_demos/trials"}  # the task's, under any artifacts root


class CheckpointPolicy:
    """A LeRobot ``pretrained_model/`` folder; its declared inputs must be what the harness
    gives (the 70-D state, dataset-sized cameras) and its output the 23-D hybrid action.

    ``execution`` (``evaluate.execution``): ``receding`` runs the policy's own action queue;
    ``ensemble`` predicts a chunk every step and returns the temporal ensemble of the chunks
    for this step (LeRobot's ``ACTTemporalEnsembler``, in the dataset's units: the
    unnormalisation is affine, so this is the mean of the normalised actions too). The action
    is then put back on the values the demos hold: grasp signals snapped to 0 / 1 at
    ``grasp_threshold``, a walk command with every component below ``stand_threshold`` zeroed.
    """

    def __init__(self, path: Path, kind: str, device: str, state_dim: int, image_hw: tuple[int, int],
                 execution=None):  # fmt: skip
        import torch

        from pipeline.policy.runtime import load_policy

        self._torch = torch
        self.path = Path(path)
        self.inner = load_policy(self.path, device=device)
        if self.inner.type != kind:
            raise ArtifactError(
                self.path / "config.json", f"type is '{self.inner.type}', evaluate.policy asks for '{kind}'"
            )
        cfg = self.inner.config
        where = self.path / "config.json"
        action = cfg.output_features.get("action")
        if action is None or tuple(action.shape) != (ACTION_DIM,):
            got = None if action is None else tuple(action.shape)
            raise ArtifactError(where, f"output_features.action has shape {got}, the hybrid action is ({ACTION_DIM},)")
        self.cameras = {}
        for key, feat in cfg.input_features.items():
            shape = tuple(feat.shape)
            if key == STATE_KEY:
                if shape != (state_dim,):
                    raise ArtifactError(where, f"input_features.{key} has shape {shape}, the state is ({state_dim},)")
            elif key.startswith(IMAGE_PREFIX):
                if shape != (3, *image_hw):
                    raise ArtifactError(where, f"input_features.{key} has shape {shape}, the dataset's images are "
                                               f"{(3, *image_hw)}")  # fmt: skip
                self.cameras[key[len(IMAGE_PREFIX) :]] = image_hw
            else:
                raise ArtifactError(where, f"input_features.{key}: an observation the harness does not provide")
        if STATE_KEY not in cfg.input_features:
            raise ArtifactError(where, f"input_features has no {STATE_KEY}")
        self.mode = execution.mode if execution is not None else "receding"
        self.grasp_threshold = execution.grasp_threshold if execution is not None else None
        self.stand_threshold = execution.stand_threshold if execution is not None else None
        self.ensembler = None
        if self.mode == "ensemble":
            from pipeline.policy import runtime

            if self.inner.type not in runtime.CHUNK_FROM_OBSERVATION:
                raise ConfigError(f"evaluate.execution.mode: ensemble needs a policy that predicts from the current "
                                  f"observation ({', '.join(runtime.CHUNK_FROM_OBSERVATION)}), not "
                                  f"'{self.inner.type}'")  # fmt: skip
            from lerobot.policies.act.modeling_act import ACTTemporalEnsembler

            chunk = getattr(cfg, "chunk_size", None) or cfg.horizon
            self.ensembler = ACTTemporalEnsembler(execution.ensemble_coeff, chunk)

    def reset(self, episode: int, seed: int) -> None:
        self._torch.manual_seed(seed)  # sampling policies (diffusion, flow) repeat per seed
        self.inner.reset()
        if self.ensembler is not None:
            self.ensembler.reset()

    def select_action(self, obs: dict) -> np.ndarray:
        torch = self._torch
        batch = {STATE_KEY: torch.from_numpy(np.asarray(obs[STATE_KEY], np.float32))[None], TASK_KEY: [obs[TASK_KEY]]}
        for cam in self.cameras:
            img = torch.from_numpy(np.ascontiguousarray(obs[IMAGE_PREFIX + cam]))
            batch[IMAGE_PREFIX + cam] = img.permute(2, 0, 1)[None].float() / 255.0
        if self.ensembler is not None:
            action = self.ensembler.update(self.inner.predict_chunk(batch))
        else:
            action = self.inner.select_action(batch)
        a = action[0].numpy().astype(np.float64)
        if self.grasp_threshold is not None:
            a[GRASP] = (a[GRASP] >= self.grasp_threshold).astype(np.float64)
        if self.stand_threshold is not None and np.all(np.abs(a[WALK]) < self.stand_threshold):
            a[WALK] = 0.0
        return a

    def describe(self) -> dict:
        return {"type": self.inner.type, "checkpoint": display_path(self.path), "execution": self.mode,
                "grasp_threshold": self.grasp_threshold, "stand_threshold": self.stand_threshold}  # fmt: skip


def trained_task(path: Path) -> str | None:
    """The task a checkpoint was trained on: LeRobot's ``train_config.json`` beside it
    (``dataset.repo_id`` = ``hoiforge/<task>_<stage>``, pipeline/artifacts/paths.py), or the
    ``metrics.json`` train_policy writes next to ``pretrained_model/`` (``data.dataset`` =
    ``<task>/<stage>/lerobot``); None when neither names one."""
    path = Path(path)
    lerobot, ours = path / "train_config.json", path.parent / "metrics.json"
    try:
        if lerobot.is_file():
            name = str(json.loads(lerobot.read_text())["dataset"]["repo_id"]).split("/")[-1]
            return next((name[: -len(s)] for s in ("_generate_demos", "_render_dataset") if name.endswith(s)), name)
        if ours.is_file():
            dataset = json.loads(ours.read_text()).get("data", {}).get("dataset")
            return str(dataset).split("/")[0] if dataset else None
    except (KeyError, TypeError, ValueError) as e:
        raise ArtifactError(lerobot if lerobot.is_file() else ours, f"unreadable ({type(e).__name__}: {e})") from e
    return None


PolicyFactory = Callable[..., Policy]


def _replay(cfg, paths, scene) -> Policy:
    ev = cfg.evaluate
    return ReplayPolicy(paths.generate_demos.trials, range(ev.first_episode, ev.first_episode + ev.episodes))


def _checkpoint(kind: str) -> PolicyFactory:
    def make(cfg, paths, scene) -> Policy:
        from pipeline.robot.observation import state_names

        ev = cfg.evaluate
        path = Path(ev.checkpoint) if ev.checkpoint else paths.train_policy.policy(ev.policy).pretrained_model
        require_dir(path, f"{ev.policy} policy checkpoint (run train_policy, or set evaluate.checkpoint)")
        task = trained_task(path)
        if task != cfg.task.name and not ev.allow_other_task:
            what = f"trained on task '{task}'" if task else "names no training task"
            raise ArtifactError(path, f"{what}, evaluating '{cfg.task.name}' needs evaluate.allow_other_task=true")
        render = cfg.generate_demos.render
        return CheckpointPolicy(path, kind, ev.device, len(state_names(scene.robot.joint_names)),
                                (render.image_height, render.image_width), ev.execution)  # fmt: skip

    return make


_POLICIES: dict[str, PolicyFactory] = {
    "replay": _replay,
    "act": _checkpoint("act"),
    "diffusion": _checkpoint("diffusion"),
    "flow": _checkpoint("flow"),
    "groot": _checkpoint("hoi_groot"),
}


def register_policy(name: str, factory: PolicyFactory) -> None:
    """Make ``evaluate.policy: NAME`` available (``factory(cfg, paths, scene)`` builds it)."""
    _POLICIES[name] = factory


def make_policy(cfg, paths, scene) -> Policy:
    """The configured policy for ``scene`` (the task's built scene)."""
    name = cfg.evaluate.policy
    if name not in _POLICIES:
        raise ConfigError(f"evaluate.policy: '{name}' is not one of {sorted(_POLICIES)}")
    return _POLICIES[name](cfg, paths, scene)
