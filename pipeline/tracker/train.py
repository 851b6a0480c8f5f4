"""Training the tracker: a supervised head start (distillation of the recorded whole-body
controller, ``TrackerEnv.label``) on the reference states of the training clips, then PPO in
the batched physics env with a behaviour-cloning term on the visited states.

The checkpoint holds the policy, optimizer, observation normalizer, learning rate, sampler
state, every RNG, the envs' physics and episode counters, and the iteration: a run killed at
any point resumes from its last checkpoint to the same result as an uninterrupted run.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from pipeline.artifacts.atomic import atomic_path
from pipeline.artifacts.live import open_live
from pipeline.tracker.config import TrainTrackerConfig
from pipeline.tracker.env import TrackerEnv
from pipeline.tracker.library import Library
from pipeline.tracker.observations import observe
from pipeline.tracker.ppo import ActorCritic, Rollout, ppo_update
from pipeline.tracker.sampler import StartSampler
from pipeline.tracker.task import TrackingTask


@dataclass
class TrainResult:
    ac: ActorCritic
    distill: dict = field(default_factory=dict)
    ppo: dict = field(default_factory=dict)
    resumed_from: int | None = None


def distillation_set(lib: Library, clips, cfg: TrainTrackerConfig) -> tuple[np.ndarray, np.ndarray]:
    """(obs [S, D], labels [S, 29]) at every reference frame of the clips that carry torques."""
    labelled = [c for c in clips if c.torque is not None]
    if not labelled:
        return np.zeros((0, 0), np.float32), np.zeros((0, 0), np.float32)
    batch = 64
    env = TrackerEnv(lib.scene, lib.kin, labelled, cfg, batch, 1.0 / lib.dt)
    items = [(c, k) for c in range(len(labelled)) for k in range(len(labelled[c]) - 1)]
    obs, labels = [], []
    for s in tqdm(range(0, len(items), batch), desc="train_tracker: distillation set", leave=False):
        chunk = items[s : s + batch]
        for i, (c, k) in enumerate(chunk):
            env.place(i, c, k)
        prev = []
        for i, (_, k) in enumerate(chunk):
            env.frame[i] = max(k - 1, 0)
            prev.append(env.label([i])[0][0])
            env.frame[i] = k
        env.last_action[: len(chunk)] = np.array(prev)
        idx = list(range(len(chunk)))
        state = env.read(idx)
        full = observe(env, _pad(state, batch), cfg, lib.bps)[: len(chunk)]
        obs.append(full)
        labels.append(env.label(idx)[0])
    return np.concatenate(obs), np.concatenate(labels).astype(np.float32)


def _pad(state, n: int):
    """A Batch of n rows (rows past the state's are copies of its first; the caller drops them)."""
    k = len(state.q)
    if k == n:
        return state
    cols = {f.name: getattr(state, f.name) for f in dataclasses.fields(state)}
    return type(state)(**{name: np.concatenate([v, np.repeat(v[:1], n - k, 0)]) for name, v in cols.items()})


def _fit(ac: ActorCritic, opt, x: torch.Tensor, y: torch.Tensor, epochs: int, bs: int, gen, sched=None) -> float:
    """Epochs of minibatch MSE regression of the actor's mean; the last epoch's mean loss."""
    n, mse = len(x), float("nan")
    for _ in range(epochs):
        perm = torch.randperm(n, generator=gen)
        total = 0.0
        for s in range(0, n, bs):
            idx = perm[s : s + bs]
            loss = ((ac.act_mean(x[idx]) - y[idx]) ** 2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
            if sched is not None:
                sched.step()
            total += loss.item() * len(idx)
        mse = total / n
    return mse


def distill(ac: ActorCritic, obs: np.ndarray, labels: np.ndarray, cfg: TrainTrackerConfig, seed: int) -> dict:
    """Regresses the actor's mean on the labels; the normalizer is fit to the set first."""
    t0 = time.perf_counter()
    if len(obs) == 0 or cfg.distill.epochs == 0:
        return {"samples": len(obs), "epochs": 0, "final_mse": None, "wall_s": 0.0}
    x, y = torch.from_numpy(obs), torch.from_numpy(labels)
    ac.norm.update(x)
    opt = torch.optim.Adam(ac.actor.parameters(), lr=cfg.distill.lr)
    gen = torch.Generator().manual_seed(seed)
    n, bs = len(x), cfg.distill.batch_size
    epochs = cfg.distill.epochs
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, T_max=epochs * max(1, n // bs))
    mse = None
    for _ in tqdm(range(epochs), desc="train_tracker: distillation", leave=False):
        perm = torch.randperm(n, generator=gen)
        total, count = 0.0, 0
        for s in range(0, n, bs):
            idx = perm[s : s + bs]
            loss = ((ac.act_mean(x[idx]) - y[idx]) ** 2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            total += loss.item() * len(idx)
            count += len(idx)
        mse = total / count
    return {"samples": int(n), "epochs": epochs, "final_mse": mse, "label_var": float(y.var(0).mean()),
            "wall_s": time.perf_counter() - t0}  # fmt: skip


def checkpoint_fingerprint(cfg: TrainTrackerConfig, lib: Library, seed: int, task_digest: str) -> str:
    """What a checkpoint depends on: the training settings (not the iteration count, the
    evaluation or the threads, so a longer run resumes a shorter one), the clips and the seed."""
    trained = dataclasses.asdict(cfg) | {"eval": None, "resume": None, "num_threads": None}
    trained["ppo"] = {k: v for k, v in trained["ppo"].items() if k not in ("iterations", "checkpoint_every")}
    clips = [c.name for c in lib.sets["train"]]
    text = json.dumps({"cfg": trained, "clips": clips, "seed": seed, "task": task_digest}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


class Trainer:
    """PPO iterations with checkpoints; ``run`` resumes from ``checkpoint`` when asked."""

    def __init__(self, lib: Library, cfg: TrainTrackerConfig, seed: int, checkpoint: Path, live_dir: Path | None,
                 fingerprint: str):  # fmt: skip
        self.lib, self.cfg, self.seed, self.path, self.live_dir, self.fp = (
            lib,
            cfg,
            seed,
            checkpoint,
            live_dir,
            fingerprint,
        )
        clips = lib.sets["train"]
        self.env = TrackerEnv(lib.scene, lib.kin, clips, cfg, cfg.num_envs, 1.0 / lib.dt)
        self.sampler = StartSampler([len(c) for c in clips], lib.dt, cfg.sampler, seed)
        self.task = TrackingTask(self.env, cfg, lib.bps, self.sampler)
        obs_dim = self.task.reset_all().shape[1]
        torch.manual_seed(seed)
        self.ac = ActorCritic(obs_dim, self.env.act_dim, cfg.model)
        self.opt = torch.optim.Adam(self.ac.parameters(), lr=cfg.ppo.lr)
        self.lr = cfg.ppo.lr
        self.gen = torch.Generator().manual_seed(seed + 1)
        self.iteration = 0
        self.distill_info: dict = {}

    # ------------------------------------------------------------ checkpoint
    def state_dict(self) -> dict:
        return {
            "fingerprint": self.fp, "iteration": self.iteration, "lr": self.lr, "model": self.ac.state_dict(),
            "optimizer": self.opt.state_dict(), "sampler": self.sampler.state_dict(), "env": self.env.get_state(),
            "gen": self.gen.get_state(), "torch_rng": torch.get_rng_state(), "distill": self.distill_info,
        }  # fmt: skip

    def save(self) -> None:
        with atomic_path(self.path) as tmp:
            torch.save(self.state_dict(), tmp)

    def load(self) -> bool:
        if not self.path.is_file():
            return False
        st = torch.load(self.path, weights_only=False)
        if st.get("fingerprint") != self.fp:
            return False
        self.iteration, self.lr = st["iteration"], st["lr"]
        self.ac.load_state_dict(st["model"])
        self.opt.load_state_dict(st["optimizer"])
        self.sampler.load_state_dict(st["sampler"])
        self.env.set_state(st["env"])
        self.gen.set_state(st["gen"])
        torch.set_rng_state(st["torch_rng"])
        self.distill_info = st["distill"]
        return True

    # --------------------------------------------------------------- phases
    def dagger(self, base_obs: np.ndarray, base_labels: np.ndarray) -> list[dict]:
        """DAgger rounds: roll out the distilled policy in physics, label the visited states
        (the labels are the frames', so every visited state has one), refit on them plus as
        many distillation samples. Returns per round the failures per 1000 policy steps."""
        d = self.cfg.distill
        if d.dagger_rounds == 0 or len(base_obs) == 0:
            return []
        gen = torch.Generator().manual_seed(self.seed + 2)
        opt = torch.optim.Adam(self.ac.actor.parameters(), lr=d.lr)
        xs, ys, rounds = [], [], []
        t0 = time.perf_counter()
        obs = self.task.reset_all()
        for r in tqdm(range(d.dagger_rounds), desc="train_tracker: DAgger", leave=False):
            fails = 0
            for _ in range(d.dagger_steps):
                o = torch.from_numpy(obs)
                with torch.no_grad():
                    a = self.ac.act_mean(o)
                    a = a + d.dagger_noise * torch.randn(a.shape, generator=gen)
                lbl, has = self.env.label()
                xs.append(obs[has])
                ys.append(lbl[has].astype(np.float32))
                step = self.task.step(a.numpy().astype(np.float64))
                fails += int((step.done & ~step.time_out).sum())
                obs = step.obs
            x = np.concatenate(xs)
            pick = torch.randint(len(base_obs), (len(x),), generator=gen).numpy()
            xt = torch.from_numpy(np.concatenate([x, base_obs[pick]]))
            yt = torch.from_numpy(np.concatenate([np.concatenate(ys), base_labels[pick]]))
            mse = _fit(self.ac, opt, xt, yt, d.dagger_epochs, d.batch_size, gen)
            rounds.append({"round": r, "samples": len(x), "mse": mse,
                           "failures_per_1k_steps": 1000 * fails / (d.dagger_steps * self.env.num_envs),
                           "wall_s": time.perf_counter() - t0})  # fmt: skip
        self.task.reset_all()
        return rounds

    def run(self, resume: bool, after_distill=None) -> TrainResult:
        cfg = self.cfg
        resumed = self.iteration if resume and self.load() else None
        if resumed is not None:
            resumed = self.iteration
        else:
            obs, labels = distillation_set(self.lib, self.lib.sets["train"], cfg)
            self.distill_info = distill(self.ac, obs, labels, cfg, self.seed)
            self.distill_info["dagger"] = self.dagger(obs, labels)
            self.save()
        if after_distill is not None and resumed is None:
            after_distill(self.ac)
        live = open_live(self.live_dir, resume=resumed is not None)
        t0 = time.perf_counter()
        samples0 = self.iteration * cfg.ppo.steps_per_env * cfg.num_envs
        obs = self.task.observe()
        history = []
        bar = tqdm(total=cfg.ppo.iterations, initial=self.iteration, desc="train_tracker: PPO", leave=False)
        while self.iteration < cfg.ppo.iterations:
            stats = self._iteration(obs)
            obs = stats.pop("obs")
            self.iteration += 1
            history.append(stats)
            if live is not None:
                live.step = self.iteration
                for k, v in stats.items():
                    live.log_metric(f"ppo/{k}", v)
                live.next_step()
            if self.iteration % cfg.ppo.checkpoint_every == 0 or self.iteration == cfg.ppo.iterations:
                self.save()
            bar.update(1)
        bar.close()
        if live is not None:
            live.end()
        wall = time.perf_counter() - t0
        samples = self.iteration * cfg.ppo.steps_per_env * cfg.num_envs - samples0
        ppo = {"iterations": self.iteration, "samples": samples, "wall_s": wall,
               "samples_per_s": samples / wall if wall > 0 else None,
               "final": history[-1] if history else None}  # fmt: skip
        return TrainResult(self.ac, self.distill_info, ppo, resumed)

    def _iteration(self, obs: np.ndarray) -> dict:
        p = self.cfg.ppo
        n = self.env.num_envs
        ro = Rollout(p.steps_per_env, n, obs.shape[1], self.env.act_dim)
        ep_rew, dones, fails = 0.0, 0, 0
        t0 = time.perf_counter()
        for t in range(p.steps_per_env):
            o = torch.from_numpy(obs)
            with torch.no_grad():
                self.ac.norm.update(o)
                dist = self.ac.dist(o)
                a = dist.mean + dist.stddev * torch.randn(dist.mean.shape, generator=self.gen)
                logp = dist.log_prob(a).sum(-1)
                v = self.ac.value(o)
            lbl, has = self.env.label()
            r = self.task.step(a.numpy().astype(np.float64))
            rew = torch.from_numpy(r.reward).float()
            # a time-out is not a failure: bootstrap its value (rsl_rl's time_outs)
            with torch.no_grad():
                rew += p.gamma * v * torch.from_numpy(r.time_out).float()
            ro.obs[t], ro.act[t], ro.logp[t], ro.value[t], ro.reward[t] = o, a, logp, v, rew
            ro.done[t] = torch.from_numpy(r.done).float()
            ro.label[t], ro.has_label[t] = torch.from_numpy(lbl).float(), torch.from_numpy(has).float()
            ep_rew += float(r.reward.mean())
            dones += int(r.done.sum())
            fails += int((r.done & ~r.time_out).sum())
            obs = r.obs
        collect = time.perf_counter() - t0
        with torch.no_grad():
            last = self.ac.value(torch.from_numpy(obs))
        ro.gae(last, p.gamma, p.lam)
        actor = self.iteration >= p.critic_warmup
        self.lr, losses = ppo_update(self.ac, self.opt, ro, p, self.lr, self.gen, actor)
        return {"obs": obs, "reward": ep_rew / p.steps_per_env, "episodes_ended": dones, "failures": fails,
                "env_steps_per_s": p.steps_per_env * n / collect, "lr": self.lr, **losses}  # fmt: skip
