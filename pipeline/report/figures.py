"""PNG figures drawn with Pillow (the project has no plotting library): grouped bar charts,
line charts and frame strips. Plain, deterministic drawing: the same numbers, the same bytes."""

from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from pipeline.artifacts.atomic import atomic_path

PALETTE = [(31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189), (140, 86, 75),
           (227, 119, 194), (127, 127, 127)]  # fmt: skip
W, H = 800, 420
LEFT, RIGHT, TOP, BOTTOM = 70, 20, 50, 110


def _font(size: int) -> ImageFont.FreeTypeFont:
    return ImageFont.load_default(size)


def _png(img: Image.Image) -> bytes:
    buf = io.BytesIO()
    img.save(buf, format="PNG", optimize=True)
    return buf.getvalue()


def write_png(path: Path, img: Image.Image) -> Path:
    with atomic_path(path) as tmp:
        tmp.write_bytes(_png(img))
    return Path(path)


def _axes(draw: ImageDraw.ImageDraw, title: str, ylabel: str, lo: float, hi: float) -> None:
    draw.text((W // 2, 18), title, fill="black", font=_font(18), anchor="mm")
    draw.line([(LEFT, TOP), (LEFT, H - BOTTOM), (W - RIGHT, H - BOTTOM)], fill="black", width=1)
    for k in range(6):
        v = lo + (hi - lo) * k / 5
        y = _y(v, lo, hi)
        draw.line([(LEFT - 4, y), (W - RIGHT, y)], fill=(225, 225, 225) if k else "black")
        draw.text((LEFT - 8, y), f"{v:.3g}", fill="black", font=_font(12), anchor="rm")
    draw.text((LEFT - 8, TOP - 16), ylabel, fill="black", font=_font(12), anchor="lm")


def _y(v: float, lo: float, hi: float) -> float:
    return H - BOTTOM - (v - lo) / (hi - lo or 1.0) * (H - BOTTOM - TOP)


def _legend(draw: ImageDraw.ImageDraw, names: list[str]) -> None:
    x = LEFT
    for k, name in enumerate(names):
        draw.rectangle([x, H - 24, x + 12, H - 12], fill=PALETTE[k % len(PALETTE)])
        draw.text((x + 16, H - 18), name, fill="black", font=_font(12), anchor="lm")
        x += 30 + int(draw.textlength(name, font=_font(12)))


def bar_chart(path: Path, title: str, groups: list[str], series: dict[str, list[float | None]],
              ylabel: str = "", ylim: tuple[float, float] = (0.0, 1.0)) -> Path:  # fmt: skip
    """Grouped bars: one group per entry of ``groups``, one bar per series (None: no bar)."""
    img = Image.new("RGB", (W, H), "white")
    draw = ImageDraw.Draw(img)
    lo, hi = ylim
    _axes(draw, title, ylabel, lo, hi)
    names = list(series)
    slot = (W - LEFT - RIGHT) / max(1, len(groups))
    bar = slot * 0.8 / max(1, len(names))
    for g, group in enumerate(groups):
        x0 = LEFT + g * slot + slot * 0.1
        for s, name in enumerate(names):
            v = series[name][g]
            if v is None or (isinstance(v, float) and math.isnan(v)):
                continue
            x = x0 + s * bar
            draw.rectangle([x, _y(min(max(v, lo), hi), lo, hi), x + bar - 2, H - BOTTOM], fill=PALETTE[s % 8])
            draw.text((x + bar / 2, _y(min(max(v, lo), hi), lo, hi) - 8), f"{v:.2f}", fill="black",
                      font=_font(11), anchor="mm")  # fmt: skip
        label = Image.new("RGBA", (int(BOTTOM * 1.6), 16), (255, 255, 255, 0))
        ImageDraw.Draw(label).text((label.width, 8), group, fill="black", font=_font(12), anchor="rm")
        label = label.rotate(35, expand=True)
        img.paste(label, (int(x0 + slot * 0.4 - label.width), H - BOTTOM + 4), label)
    _legend(draw, names)
    return write_png(path, img)


def line_chart(path: Path, title: str, curves: dict[str, tuple[np.ndarray, np.ndarray]], xlabel: str = "",
               ylabel: str = "", log_y: bool = False) -> Path:  # fmt: skip
    """One line per curve (x, y arrays); ``log_y`` plots log10 of positive values."""
    img = Image.new("RGB", (W, H), "white")
    draw = ImageDraw.Draw(img)
    prepared = {}
    for name, (x, y) in curves.items():
        x, y = np.asarray(x, float), np.asarray(y, float)
        keep = np.isfinite(x) & np.isfinite(y) & ((y > 0) if log_y else True)
        if keep.sum() >= 1:
            prepared[name] = (x[keep], np.log10(y[keep]) if log_y else y[keep])
    ys = np.concatenate([y for _, y in prepared.values()]) if prepared else np.array([0.0, 1.0])
    xs = np.concatenate([x for x, _ in prepared.values()]) if prepared else np.array([0.0, 1.0])
    lo, hi = float(ys.min()), float(ys.max())
    if hi - lo < 1e-12:
        lo, hi = lo - 0.5, hi + 0.5
    x_lo, x_hi = float(xs.min()), float(xs.max()) or 1.0
    _axes(draw, title, f"log10 {ylabel}" if log_y else ylabel, lo, hi)
    draw.text(((LEFT + W - RIGHT) // 2, H - BOTTOM + 30), xlabel, fill="black", font=_font(12), anchor="mm")
    for k in range(6):
        xv = x_lo + (x_hi - x_lo) * k / 5
        px = LEFT + (xv - x_lo) / (x_hi - x_lo or 1.0) * (W - LEFT - RIGHT)
        draw.text((px, H - BOTTOM + 12), f"{xv:.4g}", fill="black", font=_font(11), anchor="mm")
    for s, (x, y) in enumerate(prepared.values()):
        px = LEFT + (x - x_lo) / (x_hi - x_lo or 1.0) * (W - LEFT - RIGHT)
        py = [_y(v, lo, hi) for v in y]
        pts = list(zip(px.tolist(), py, strict=True))
        if len(pts) == 1:
            draw.ellipse([pts[0][0] - 3, pts[0][1] - 3, pts[0][0] + 3, pts[0][1] + 3], fill=PALETTE[s % 8])
        else:
            draw.line(pts, fill=PALETTE[s % 8], width=2)
    _legend(draw, list(prepared))
    return write_png(path, img)


def frame_strip(path: Path, frames: list[np.ndarray], labels: list[str]) -> Path:
    """Frames side by side, each captioned (e.g. its time)."""
    h, w = frames[0].shape[:2]
    img = Image.new("RGB", (w * len(frames), h + 20), "white")
    draw = ImageDraw.Draw(img)
    for k, (frame, label) in enumerate(zip(frames, labels, strict=True)):
        img.paste(Image.fromarray(frame), (k * w, 0))
        draw.text((k * w + w // 2, h + 10), label, fill="black", font=_font(12), anchor="mm")
    return write_png(path, img)
