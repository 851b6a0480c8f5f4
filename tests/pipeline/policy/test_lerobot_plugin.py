"""LeRobot's own tools see the project's policies: the ``lerobot_policy_hoiforge`` distribution
(what ``make setup`` installs) registers them, and ``lerobot-train`` trains them unchanged."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from pipeline.paths import PROJECT_ROOT

PLUGIN = PROJECT_ROOT / "plugins" / "lerobot_policy_hoiforge"
ENV = {**os.environ, "MUJOCO_GL": "egl", "HF_HUB_OFFLINE": "1", "OMP_NUM_THREADS": "1"}


def test_installed_distribution_registers_the_policy_types(tmp_path):
    # What an install leaves on sys.path: the package and its dist-info (metadata Name).
    site = tmp_path / "site"
    site.mkdir()
    (site / "lerobot_policy_hoiforge").symlink_to(PLUGIN / "lerobot_policy_hoiforge")
    info = site / "lerobot_policy_hoiforge-0.1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: lerobot_policy_hoiforge\nVersion: 0.1.0\n")
    code = (
        "from lerobot.utils.import_utils import register_third_party_plugins\n"
        "register_third_party_plugins()\n"
        "from lerobot.configs.policies import PreTrainedConfig\n"
        "print(sorted(set(PreTrainedConfig.get_known_choices()) & {'flow', 'hoi_groot'}))\n"
    )
    env = {**ENV, "PYTHONPATH": str(site)}  # not the repository: the plugin finds it itself
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=300)  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert proc.stdout.strip().splitlines()[-1] == "['flow', 'hoi_groot']"


@pytest.mark.slow
@pytest.mark.parametrize(
    ("kind", "args"),
    [
        ("flow", ["--policy.image_size=32", "--policy.vision_channels=[16,32]", "--policy.dim_model=32",
                  "--policy.n_heads=2", "--policy.dim_feedforward=64"]),
        ("hoi_groot", ["--policy.image_size=32", "--policy.dim_model=32", "--policy.n_heads=2",
                       "--policy.n_dit_layers=1"]),
    ],
)  # fmt: skip
def test_lerobot_train_trains_them_unchanged(tmp_path, tiny_dataset, kind, args):
    package = "pipeline.policy." + {"flow": "flow", "hoi_groot": "hoi_groot"}[kind]
    out = tmp_path / "run"
    cmd = [str(Path(sys.executable).with_name("lerobot-train")), f"--policy.type={kind}",
           f"--policy.discover_packages_path={package}", "--policy.text_encoder=hashing", "--policy.text_dim=64",
           *args, "--policy.device=cpu", "--policy.push_to_hub=false", "--dataset.repo_id=local/policy_test",
           f"--dataset.root={tiny_dataset}", "--steps=2", "--batch_size=2", "--num_workers=0", "--save_freq=2",
           "--log_freq=1", "--eval_freq=0", "--wandb.enable=false", f"--output_dir={out}"]  # fmt: skip
    env = {**ENV, "PYTHONPATH": str(PROJECT_ROOT)}
    proc = subprocess.run(cmd, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    model = out / "checkpoints" / "last" / "pretrained_model"
    assert json.loads((model / "config.json").read_text())["type"] == kind
    assert (model / "model.safetensors").is_file() and (model / "policy_preprocessor.json").is_file()
