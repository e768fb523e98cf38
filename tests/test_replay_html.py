"""Meshcat HTML replays of a checkpoint's run, and that they render in headless Chromium."""

import json
import shutil
import subprocess

import numpy as np
import pytest
import torch

from diagrams.cli import main
from systems.checkpoint import save_checkpoint
from systems.networks import make_networks


@pytest.fixture(scope="module")
def replay(tmp_path_factory):
    """A 1 s closed-loop run of a checkpoint (actor that holds the nominal pose) written as HTML."""
    root = tmp_path_factory.mktemp("replay")
    networks = make_networks("moral_blind", seed=0)
    with torch.no_grad():
        last = networks.actor.mlp.linear_layers()[-1]
        last.weight.zero_()
        last.bias.zero_()
    ckpt = save_checkpoint(root / "hold.pt", networks, config={})
    html = root / "replay.html"
    return ckpt, html, root


def test_simulate_checkpoint_writes_a_self_contained_replay(replay, capsys):
    ckpt, html, _ = replay
    code = main(["simulate", "--robot", "a1", "--variant", "moral_blind", "--checkpoint", str(ckpt),
                 "--seconds", "1", "--html", str(html), "--json"])
    assert code == 0
    result = json.loads(capsys.readouterr().out)
    assert result["controller"] == f"moral_blind:{ckpt}" and result["html"] == str(html) and not result["fell"]
    text = html.read_text()
    assert "<html" in text[:500].lower() and len(text) > 500_000  # the viewer's JavaScript is inlined
    assert "a1" in text and "src=\"http" not in text  # no script fetched from the network


@pytest.mark.skipif(shutil.which("chromium") is None, reason="Debian's `chromium` is not installed")
def test_replay_renders_in_headless_chromium(replay):
    import matplotlib.image

    _, html, root = replay
    if not html.exists():
        pytest.skip("the replay test did not write the HTML")
    shot = root / "shot.png"
    # Headless chromium renders this in about 4 s but now and then hangs at start-up on the CI machine
    # (once in a full suite run, 180 s without a window); a second try with a fresh profile tells a
    # hung browser from a replay that does not render, which fails both tries.
    for attempt in range(2):
        command = ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                   "--disable-background-networking", "--disable-component-update", "--disable-sync",
                   f"--user-data-dir={root / f'profile{attempt}'}", "--window-size=800,600",
                   "--virtual-time-budget=5000", f"--screenshot={shot}", html.resolve().as_uri()]
        try:
            subprocess.run(command, capture_output=True, timeout=120, check=False)
            break
        except subprocess.TimeoutExpired:
            continue
    assert shot.exists(), "chromium wrote no screenshot"
    image = matplotlib.image.imread(shot)[..., :3]
    assert image.shape[:2] == (600, 800)
    # The viewer draws a grey world; the robot (blue base, orange legs) is the only saturated colour.
    saturation = image.max(axis=2) - image.min(axis=2)
    assert np.count_nonzero(saturation > 0.3) > 200, "no robot in the rendered replay"
    assert np.std(image) > 0.01  # not a blank page
