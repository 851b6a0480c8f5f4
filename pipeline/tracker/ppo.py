"""A compact PPO (clipped surrogate, GAE, adaptive learning rate by KL, as rsl_rl's) with an
observation normalizer and an optional behaviour-cloning term toward the distillation labels.

Written here rather than taken from rsl-rl-lib: the project's environment is frozen (no new
dependency), and the tracker needs two things rsl-rl's runner does not give: the BC term on
rollout states and a checkpoint that also holds the envs' physics and the sampler's state.
"""

from __future__ import annotations

import itertools

import numpy as np
import torch
from torch import nn

from pipeline.tracker.config import ModelConfig, PpoConfig


def mlp(sizes: list[int]) -> nn.Sequential:
    layers: list[nn.Module] = []
    for a, b in itertools.pairwise(sizes[:-1]):
        layers += [nn.Linear(a, b), nn.ELU()]
    layers.append(nn.Linear(sizes[-2], sizes[-1]))
    return nn.Sequential(*layers)


class Normalizer(nn.Module):
    """Running mean / variance of observations (Welford over batches), clipped to +-5 sigma."""

    def __init__(self, dim: int):
        super().__init__()
        self.register_buffer("mean", torch.zeros(dim))
        self.register_buffer("var", torch.ones(dim))
        self.register_buffer("count", torch.tensor(1e-4))

    def update(self, x: torch.Tensor) -> None:
        b_mean, b_var, b = x.mean(0), x.var(0, unbiased=False), x.shape[0]
        total = self.count + b
        delta = b_mean - self.mean
        self.mean += delta * b / total
        self.var = (self.var * self.count + b_var * b + delta**2 * self.count * b / total) / total
        self.count = total

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.clamp((x - self.mean) / torch.sqrt(self.var + 1e-8), -5.0, 5.0)


class ActorCritic(nn.Module):
    def __init__(self, obs_dim: int, act_dim: int, cfg: ModelConfig):
        super().__init__()
        self.norm = Normalizer(obs_dim)
        self.actor = mlp([obs_dim, *cfg.actor_hidden, act_dim])
        self.critic = mlp([obs_dim, *cfg.critic_hidden, 1])
        self.log_std = nn.Parameter(torch.full((act_dim,), float(np.log(cfg.init_std))))

    def act_mean(self, obs: torch.Tensor) -> torch.Tensor:
        return self.actor(self.norm(obs))

    def value(self, obs: torch.Tensor) -> torch.Tensor:
        return self.critic(self.norm(obs)).squeeze(-1)

    def dist(self, obs: torch.Tensor) -> torch.distributions.Normal:
        return torch.distributions.Normal(self.act_mean(obs), self.log_std.exp())


class Rollout:
    """One iteration's transitions, [T, N, ...]."""

    def __init__(self, steps: int, n: int, obs_dim: int, act_dim: int):
        z = torch.zeros
        self.obs, self.act = z(steps, n, obs_dim), z(steps, n, act_dim)
        self.logp, self.value, self.reward = z(steps, n), z(steps, n), z(steps, n)
        self.done, self.label, self.has_label = z(steps, n), z(steps, n, act_dim), z(steps, n)
        self.adv, self.ret = z(steps, n), z(steps, n)

    def gae(self, last_value: torch.Tensor, gamma: float, lam: float) -> None:
        adv = torch.zeros_like(last_value)
        for t in reversed(range(self.reward.shape[0])):
            nxt = last_value if t == self.reward.shape[0] - 1 else self.value[t + 1]
            nonterminal = 1.0 - self.done[t]
            delta = self.reward[t] + gamma * nxt * nonterminal - self.value[t]
            adv = delta + gamma * lam * nonterminal * adv
            self.adv[t] = adv
        self.ret = self.adv + self.value


def ppo_update(ac: ActorCritic, opt: torch.optim.Optimizer, ro: Rollout, cfg: PpoConfig, lr: float,
               gen: torch.Generator, actor: bool) -> tuple[float, dict[str, float]]:  # fmt: skip
    """Epochs x minibatches of PPO; returns the adapted learning rate and loss statistics."""
    flat = {k: getattr(ro, k).reshape(-1, *getattr(ro, k).shape[2:]) for k in
            ("obs", "act", "logp", "value", "adv", "ret", "label", "has_label")}  # fmt: skip
    adv = flat["adv"]
    flat["adv"] = (adv - adv.mean()) / (adv.std() + 1e-8)
    n = flat["obs"].shape[0]
    mb = max(1, n // cfg.minibatches)
    stats = {"policy": 0.0, "value": 0.0, "bc": 0.0, "kl": 0.0, "entropy": 0.0}
    count = 0
    for _ in range(cfg.epochs):
        perm = torch.randperm(n, generator=gen)
        for s in range(0, n - mb + 1, mb):
            idx = perm[s : s + mb]
            b = {k: v[idx] for k, v in flat.items()}
            dist = ac.dist(b["obs"])
            logp = dist.log_prob(b["act"]).sum(-1)
            ratio = torch.exp(logp - b["logp"])
            surr = -torch.min(ratio * b["adv"], torch.clamp(ratio, 1 - cfg.clip, 1 + cfg.clip) * b["adv"]).mean()
            v = ac.value(b["obs"])
            v_clip = b["value"] + torch.clamp(v - b["value"], -cfg.clip, cfg.clip)
            v_loss = torch.max((v - b["ret"]) ** 2, (v_clip - b["ret"]) ** 2).mean()
            ent = dist.entropy().sum(-1).mean()
            w = b["has_label"]
            bc = ((dist.mean - b["label"]) ** 2).mean(-1).mul(w).sum() / w.sum().clamp(min=1.0)
            loss = cfg.value_coef * v_loss
            if actor:
                loss = loss + surr - cfg.entropy_coef * ent + cfg.bc_coef * bc
            opt.zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(ac.parameters(), cfg.max_grad_norm)
            opt.step()
            with torch.no_grad():
                kl = (logp - b["logp"]).neg().mean().abs().item() if actor else 0.0
            if actor and kl > 2 * cfg.desired_kl:
                lr = max(lr / 1.5, 1e-5)
            elif actor and kl < cfg.desired_kl / 2:
                lr = min(lr * 1.5, 1e-2)
            for g in opt.param_groups:
                g["lr"] = lr
            stats["policy"] += surr.item()
            stats["value"] += v_loss.item()
            stats["bc"] += bc.item()
            stats["kl"] += kl
            stats["entropy"] += ent.item()
            count += 1
    return lr, {k: v / max(count, 1) for k, v in stats.items()}
