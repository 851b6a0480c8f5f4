"""The key-action HOI generator: denoiser, diffusion, normalizer and per-task conditions in
one object that saves to and loads from one checkpoint, and generates long motions
autoregressively over overlapping windows."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
import torch

from pipeline.hoi.dataset import Normalizer, TaskContext
from pipeline.hoi.diffusion import Diffusion
from pipeline.hoi.dit.configuration_dit import (
    DiffusionConfig,
    DitConfig,
    DitShape,
    InitTiming,
    SamplingConfig,
    SamplingInit,
)
from pipeline.hoi.dit.modeling_dit import DitDenoiser
from pipeline.hoi.interpolation import interpolate, uniform_times
from pipeline.hoi.masks import condition_mask
from pipeline.hoi.query import HoiQuery
from pipeline.hoi.representation import GROUPS, HoiSequence, PlanarFrame, to_canonical
from pipeline.hoi.retrieval import RetrievedInit, point_in_frame
from pipeline.hoi.windows import WindowConfig, from_tokens, pad_keys, tokens, window_plan, window_tokens


def check_sampling(sampling: SamplingConfig, noise_max_fraction: float = 1.0) -> None:
    """Fail on a sampling init the generator does not know (before any data is loaded), or
    one that visits noise levels a model trained up to ``noise_max_fraction`` never saw."""
    SamplingInit(sampling.init), InitTiming(sampling.init_timing)  # raise on a name they do not know
    if not 0.0 < sampling.init_strength <= 1.0:
        raise ValueError(f"train_dit.sampling.init_strength must be in (0, 1], got {sampling.init_strength}")
    unknown = [g for g in sampling.init_hold if g not in GROUPS]
    if unknown:
        raise ValueError(f"train_dit.sampling.init_hold: unknown feature groups {unknown} (known: {', '.join(GROUPS)})")
    strength = sampling.init_strength if sampling.init == "retrieval" else 1.0
    if strength > noise_max_fraction + 1e-9:
        raise ValueError(f"train_dit.sampling: init {sampling.init} at strength {strength} visits noise levels "
                         f"above train_dit.train.noise_max_fraction {noise_max_fraction} (never trained)")  # fmt: skip


class HoiGenerator:
    def __init__(
        self,
        dit: DitConfig,
        diffusion: DiffusionConfig,
        window: WindowConfig,
        shape: DitShape,
        normalizer: Normalizer,
        contexts: dict[str, TaskContext],
        basis: np.ndarray,
        names: dict[str, list[str]],
    ):
        self.dit_cfg, self.diffusion_cfg, self.window = dit, diffusion, window
        self.shape, self.normalizer, self.contexts, self.basis = shape, normalizer, contexts, basis
        self.names = names  # joint_names, keypoint_names
        self.model = DitDenoiser(dit, shape)
        self.diffusion = Diffusion(diffusion)

    # -- checkpoints ---------------------------------------------------------------------
    def state(self) -> dict:
        return {
            "configs": {
                "dit": dataclasses.asdict(self.dit_cfg),
                "diffusion": dataclasses.asdict(self.diffusion_cfg),
                "window": dataclasses.asdict(self.window),
                "shape": dataclasses.asdict(self.shape),
            },
            "model": self.model.state_dict(),
            "normalizer": self.normalizer.state(),
            "contexts": {k: dataclasses.asdict(c) for k, c in self.contexts.items()},
            "basis": self.basis,
            "names": self.names,
        }

    @classmethod
    def from_state(cls, state: dict) -> HoiGenerator:
        c = state["configs"]
        gen = cls(
            DitConfig(**c["dit"]),
            DiffusionConfig(**c["diffusion"]),
            WindowConfig(**c["window"]),
            DitShape(**c["shape"]),
            Normalizer.from_state(state["normalizer"]),
            {k: TaskContext(**v) for k, v in state["contexts"].items()},
            state["basis"],
            state["names"],
        )
        gen.model.load_state_dict(state["model"])
        return gen

    # -- generation ----------------------------------------------------------------------
    def _like(self) -> HoiSequence:
        return HoiSequence.from_features(
            np.zeros(1), np.zeros((1, self.shape.channels - 1)), self.names["joint_names"],
            self.names["keypoint_names"],
        )  # fmt: skip

    @torch.no_grad()
    def generate_keys(
        self, query: HoiQuery, sampling: SamplingConfig, seed: int, init: RetrievedInit | None = None
    ) -> HoiSequence:
        """Autoregressive key actions: each window's prefix is the previous windows' output.

        With ``sampling.init: retrieval``, ``init`` (:func:`pipeline.hoi.retrieval.retrieved_keys`)
        starts every window: its keys of that window in their own canonical frame, diffused to
        ``sampling.init_strength``; with ``sampling.init_timing`` ``retrieval`` (or ``matched``
        and the retrieved sequence had the query's key count) its key times are kept.
        """
        check_sampling(sampling)
        if sampling.init == "retrieval" and (init is None or len(init.keys) != query.n_keys):
            raise ValueError("train_dit.sampling.init 'retrieval' needs the retrieved keys of the query "
                             f"({query.n_keys}), got {None if init is None else len(init.keys)}")  # fmt: skip
        init_keys = init.keys if sampling.init == "retrieval" else None
        keep_times = init_keys is not None and (
            sampling.init_timing == "retrieval"
            or (sampling.init_timing == "matched" and init.source_keys == query.n_keys)
        )
        self.model.eval()
        k, like = self.window.keys, self._like()
        n = max(query.n_keys, k)
        if init_keys is not None and len(init_keys) < n:
            init_keys = pad_keys(init_keys, n)
        ctx = self.contexts[query.task]
        text = torch.as_tensor(ctx.text[ctx.prompts.index(query.prompt)] if query.prompt in ctx.prompts
                               else ctx.text[0])[None]  # fmt: skip
        bps = torch.as_tensor(ctx.bps)[None]
        feats = np.zeros((n, self.shape.channels - 1))
        times = np.zeros(n)
        feats[0], times[0] = query.initial.features()[0], query.initial.t[0]
        gen = torch.Generator().manual_seed(seed)
        for w in window_plan(n, self.window):
            span = slice(w.start, w.start + w.prefix)
            prefix = HoiSequence.from_features(times[span], feats[span], like.joint_names, like.keypoint_names)
            frame = PlanarFrame.of_root(prefix, 0)
            mask = condition_mask(w, k, like.layout, self.window.waypoint_every)
            cond = np.zeros_like(mask, dtype=np.float64)
            cond[: w.prefix] = tokens(to_canonical(prefix, frame))
            cond[0, 0] = 0.0
            xy = like.layout.slices["obj_pos"].start + 1
            for slot in range(w.prefix, k):
                if mask[slot, xy] and (w.start + slot) in query.waypoints:
                    cond[slot, xy : xy + 2] = point_in_frame(query.waypoints[w.start + slot], frame)
            if w.is_last:
                cond[k - 1, xy : xy + 3] = point_in_frame(np.asarray(query.target, dtype=np.float64), frame)
            c = torch.as_tensor(self.normalizer.norm(cond, query.task).astype(np.float32) * mask)[None]
            m = torch.as_tensor(mask)[None]
            x_init, hold = self._window_init(init_keys, w, query.task, keep_times, sampling.init_hold)
            x = self.diffusion.sample(self.model, c, m, text, bps, sampling.sampler, sampling.ddim_steps, gen,
                                      x_init, sampling.init_strength, hold)  # fmt: skip
            x = self.normalizer.denorm(x[0].numpy().astype(np.float64), query.task)
            x[: w.prefix] = cond[: w.prefix]  # exact (denorm(norm(v)) rounds in float32)
            part = from_tokens(x, frame, times[w.start], like)
            feats[w.start : w.start + k], times[w.start : w.start + k] = part.features(), part.t
        out = HoiSequence.from_features(times, feats, like.joint_names, like.keypoint_names)
        return out.take(slice(0, query.n_keys)) if query.n_keys < n else out

    def _window_init(self, init_keys: HoiSequence | None, w, task: str, keep_times: bool, groups=()):
        """Window ``w``'s start tokens from the retrieved keys (normalized, their own canonical
        frame, as training cuts windows) and the channels held to them: tau with
        ``keep_times``. (None, None) without retrieved keys."""
        if init_keys is None:
            return None, None
        x = window_tokens(init_keys, w, self.window.keys)[0]
        x_init = torch.as_tensor(self.normalizer.norm(x, task).astype(np.float32))[None]
        if not keep_times and not groups:
            return x_init, None
        hold = torch.zeros_like(x_init)
        hold[..., 0] = float(keep_times)  # tau: the key times of the retrieved motion
        for g in groups:  # feature groups after tau (token channel 0)
            s = init_keys.layout.slices[g]
            hold[..., s.start + 1 : s.stop + 1] = 1.0
        return x_init, hold

    def generate_dense(
        self,
        query: HoiQuery,
        sampling: SamplingConfig,
        seed: int,
        contact_mode: str,
        init: RetrievedInit | None = None,
        post: Callable[[HoiSequence], HoiSequence] | None = None,
    ):
        """Key actions (``init`` as in :meth:`generate_keys`), passed through ``post`` when
        given (e.g. :class:`~pipeline.hoi.footlock.FootLocker`), then the dense motion at
        ``sampling.output_hz``: (keys, dense)."""
        keys = self.generate_keys(query, sampling, seed, init)
        if post is not None:
            keys = post(keys)
        t = keys.t[0] + uniform_times(keys.t[-1] - keys.t[0], sampling.output_hz)
        return keys, interpolate(keys, t, contact_mode)
