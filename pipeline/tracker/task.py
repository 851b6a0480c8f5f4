"""The tracking task over a :class:`TrackerEnv`: observation, reward, termination, resets from
the adaptive sampler. ``step`` follows the usual vectorised-env contract: observations,
rewards, dones and time-outs (done by the clip's end or the episode limit, to bootstrap)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.tracker.config import TrainTrackerConfig
from pipeline.tracker.env import TrackerEnv
from pipeline.tracker.observations import observe
from pipeline.tracker.rewards import rewards
from pipeline.tracker.sampler import StartSampler
from pipeline.tracker.termination import REASONS, any_termination, terminations


@dataclass
class StepResult:
    obs: np.ndarray  # [N, D] after the auto-reset of finished envs
    reward: np.ndarray  # [N]
    done: np.ndarray  # [N] bool
    time_out: np.ndarray  # [N] bool: done without failure (bootstrap the value)
    label: np.ndarray  # [N, 29] distillation labels of the new frames (obs rows)
    has_label: np.ndarray  # [N] bool
    terms: dict[str, np.ndarray]
    reasons: dict[str, np.ndarray]


class TrackingTask:
    def __init__(self, env: TrackerEnv, cfg: TrainTrackerConfig, bps: np.ndarray, sampler: StartSampler | None):
        self.env, self.cfg, self.bps, self.sampler = env, cfg, bps, sampler

    def reset_all(self) -> np.ndarray:
        for i in range(self.env.num_envs):
            self.env.place(i, *self.sampler.sample())
        return self.observe()

    def observe(self) -> np.ndarray:
        return observe(self.env, self.env.read(), self.cfg, self.bps)

    def step(self, actions: np.ndarray) -> StepResult:
        env, cfg = self.env, self.cfg
        env.step_physics(actions)
        s = env.read()
        ref = env.reference(0)
        reward, terms = rewards(env, s, ref, cfg.reward, cfg.contact_guidance)
        reasons = terminations(env, s, ref, cfg.termination, cfg.contact_guidance)
        failed = any_termination(reasons) if cfg.termination.enabled else np.zeros(env.num_envs, dtype=bool)
        time_out = (env.at_clip_end() | (env.steps >= env.max_steps)) & ~failed
        done = failed | time_out
        for i in np.flatnonzero(done):
            self.sampler.update(int(env.clip_id[i]), int(env.frame[i]), bool(failed[i]))
            env.place(i, *self.sampler.sample())
        obs = observe(env, env.read(), cfg, self.bps) if done.any() else observe(env, s, cfg, self.bps)
        label, has = env.label()
        return StepResult(obs, reward, done, time_out, label, has, terms, {k: reasons[k] for k in REASONS})
