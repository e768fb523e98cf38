"""systems/networks.py and systems/checkpoint.py: sizes, init, normaliser, numpy path, checkpoints."""

import copy
import os

import numpy as np
import pytest
import torch

from systems import checkpoint
from systems.checkpoint import CheckpointError, NumpyMLP, NumpyNormalizer, load_checkpoint, save_checkpoint
from systems.networks import EmpiricalNormalizer, NetworkConfig, make_networks

# (actor input, critic input) per variant, from the paper's observation definitions.
INPUT_SIZES = {"moral": (77, 221), "moral_blind": (77, 113), "moral_plus": (77, 221), "ppal": (185, 221)}


def _with_statistics(networks, seed=0):
    """Give every normaliser non-trivial statistics (as after some training)."""
    rng = np.random.default_rng(seed)
    networks.train()
    for norm in (networks.estimator_normalizer, networks.actor_normalizer, networks.critic_normalizer):
        norm.update(torch.as_tensor(rng.normal(0.5, 2.0, (64, norm.size)), dtype=torch.float32))
    return networks.eval()


def _norm_relative(a, b):
    return np.linalg.norm(np.asarray(a) - np.asarray(b)) / np.linalg.norm(np.asarray(b))


@pytest.mark.parametrize("name", sorted(INPUT_SIZES))
def test_layer_sizes_follow_the_paper(name):
    networks = make_networks(name, seed=0)
    actor_in, critic_in = INPUT_SIZES[name]
    assert networks.layer_sizes() == {"estimator": [270, 512, 256, 64, 20], "actor": [actor_in, 512, 256, 128, 12],
                                      "critic": [critic_in, 512, 256, 128, 1]}
    assert networks.actor_normalizer.size == actor_in and networks.critic_normalizer.size == critic_in
    assert networks.estimator_normalizer.size == 270
    for mlp in (networks.estimator.mlp, networks.actor.mlp, networks.critic.mlp):
        acts = mlp.activations()
        assert len(acts) == 3 and all(isinstance(a, torch.nn.LeakyReLU) and a.negative_slope == 0.01 for a in acts)


def test_init_is_deterministic_per_seed_and_leaves_global_rng_alone():
    before = torch.get_rng_state()
    a, b, c = make_networks("ppal", 7), make_networks("ppal", 7), make_networks("ppal", 8)
    assert torch.equal(torch.get_rng_state(), before)
    sa, sb, sc = a.state_dict(), b.state_dict(), c.state_dict()
    assert all(torch.equal(sa[k], sb[k]) for k in sa)
    assert not torch.equal(sa["actor_critic.actor.mlp.layers.0.weight"], sc["actor_critic.actor.mlp.layers.0.weight"])
    # The actor's stream does not depend on the critic's size: a blind-critic variant shares actor weights.
    plus, blind = make_networks("moral_plus", 7).state_dict(), make_networks("moral_blind", 7).state_dict()
    assert torch.equal(plus["actor_critic.actor.mlp.layers.0.weight"], blind["actor_critic.actor.mlp.layers.0.weight"])


def test_action_std_is_fixed_unless_configured():
    fixed = make_networks("ppal", 0, NetworkConfig(action_std=0.3))
    assert not fixed.actor.std.requires_grad and torch.allclose(fixed.actor.std, torch.full((12,), 0.3))
    assert "actor_critic.actor.std" not in {n for n, p in fixed.named_parameters() if p.requires_grad}
    learned = make_networks("ppal", 0, NetworkConfig(learn_action_std=True))
    assert learned.actor.std.requires_grad
    with pytest.raises(ValueError, match="action_std"):
        make_networks("ppal", 0, NetworkConfig(action_std=0.0))


def test_actor_critic_sampling_and_log_prob():
    networks = make_networks("moral", 0, NetworkConfig(action_std=0.5))
    obs = torch.randn(5, 77, generator=torch.Generator().manual_seed(1))
    ac = networks.actor_critic
    a1 = ac.act(obs, torch.Generator().manual_seed(3))
    a2 = ac.act(obs, torch.Generator().manual_seed(3))
    assert torch.equal(a1, a2) and not torch.equal(a1, ac.act(obs, torch.Generator().manual_seed(4)))
    mean = networks.actor(obs)
    expected = (-0.5 * ((a1 - mean) / 0.5) ** 2 - np.log(0.5) - 0.5 * np.log(2 * np.pi)).sum(-1)
    torch.testing.assert_close(ac.log_prob(obs, a1), expected)
    assert ac.evaluate(torch.zeros(3, 221)).shape == (3, 1)


def test_normalizer_matches_numpy_statistics_over_batches():
    rng = np.random.default_rng(0)
    batches = [rng.normal([1.0, -2.0, 5.0], [0.5, 3.0, 0.1], (n, 3)) for n in (1, 7, 50, 200)]
    norm = EmpiricalNormalizer(3, epsilon=1e-2).double()
    for b in batches:
        norm.update(torch.as_tensor(b))
    data = np.concatenate(batches)
    np.testing.assert_allclose(norm.mean.numpy(), data.mean(0), rtol=1e-12)
    np.testing.assert_allclose(norm.var.numpy(), data.var(0), rtol=1e-10)
    np.testing.assert_allclose(norm.std.numpy(), data.std(0), rtol=1e-10)
    assert int(norm.count) == len(data)
    x = rng.normal(size=(4, 3))
    np.testing.assert_allclose(norm(torch.as_tensor(x)).numpy(), (x - data.mean(0)) / (data.std(0) + 1e-2),
                               rtol=1e-10)
    frozen = norm.mean.clone()
    norm.eval()
    norm.update(torch.full((10, 3), 100.0, dtype=torch.float64))
    assert torch.equal(norm.mean, frozen) and int(norm.count) == len(data)


def test_normalizer_clip():
    norm = EmpiricalNormalizer(2, epsilon=0.0, clip=3.0)
    y = norm(torch.tensor([[10.0, -0.5], [-10.0, 2.0]]))
    assert torch.equal(y, torch.tensor([[3.0, -0.5], [-3.0, 2.0]]))


@pytest.mark.parametrize("net", ["actor", "estimator", "critic"])
def test_numpy_path_agrees_with_torch(net):
    networks = make_networks("ppal", 3)
    mlp = getattr(networks, net).mlp
    x = np.random.default_rng(1).standard_normal((20, mlp.input_size))
    exact = copy.deepcopy(mlp).double()(torch.as_tensor(x)).detach().numpy()
    numpy64 = NumpyMLP.from_torch(mlp, np.float64)
    assert numpy64.weights[0].flags.c_contiguous and numpy64.weights[0].dtype == np.float64
    assert numpy64.negative_slope == 0.01
    np.testing.assert_allclose(numpy64(x), exact, rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(np.stack([numpy64(row) for row in x]), exact, rtol=1e-6, atol=1e-12)
    numpy32 = NumpyMLP.from_torch(mlp, np.float32)
    assert numpy32.weights[0].dtype == np.float32
    # float32 rounding makes near-zero outputs meaningless elementwise; compare whole output vectors.
    for row, ref in zip(x, exact):
        assert _norm_relative(numpy32(row), ref) < 1e-6


def test_numpy_normalizer_agrees_with_torch():
    networks = _with_statistics(make_networks("ppal", 0))
    x = np.random.default_rng(2).standard_normal(185)
    torch_out = copy.deepcopy(networks.actor_normalizer).double()(torch.as_tensor(x)).numpy()
    np.testing.assert_allclose(NumpyNormalizer.from_torch(networks.actor_normalizer)(x), torch_out, rtol=1e-12)


# --- checkpoints ------------------------------------------------------------------------------------
def _outputs(networks, seed=5):
    g = torch.Generator().manual_seed(seed)
    sizes = networks.layer_sizes()
    with torch.no_grad():
        return (networks.estimate(torch.randn(3, 270, generator=g)),
                networks.actor_mean(torch.randn(3, sizes["actor"][0], generator=g)),
                networks.critic(networks.critic_normalizer(torch.randn(3, sizes["critic"][0], generator=g))))


def test_checkpoint_round_trip(tmp_path):
    networks = _with_statistics(make_networks("ppal", 11, NetworkConfig(action_std=0.4, normalizer_clip=5.0)))
    config = {"variant": "ppal", "ppo": {"gamma": 0.997, "epochs": 4}, "seed": 11}
    path = save_checkpoint(tmp_path / "model.pt", networks, config, extra={"iteration": 42})
    assert sorted(os.listdir(tmp_path)) == ["model.pt"]  # no temporary file left behind
    loaded, loaded_config, extra = load_checkpoint(path, expected_variant="ppal")
    assert loaded_config == config and extra == {"iteration": 42}
    assert not loaded.training and loaded.config == networks.config
    assert loaded.actor_normalizer.clip == 5.0
    original, restored = networks.state_dict(), loaded.state_dict()
    assert original.keys() == restored.keys() and all(torch.equal(original[k], restored[k]) for k in original)
    for a, b in zip(_outputs(networks), _outputs(loaded)):
        assert torch.equal(a, b)
    payload = torch.load(path, weights_only=True)
    assert payload["variant"] == "ppal" and payload["layer_sizes"]["actor"] == [185, 512, 256, 128, 12]
    assert payload["action_std"] == pytest.approx([0.4] * 12)
    assert payload["network_config"]["normalizer_clip"] == 5.0


def test_crash_during_save_keeps_the_old_checkpoint(tmp_path, monkeypatch):
    path = tmp_path / "model.pt"
    first = make_networks("moral", 1)
    save_checkpoint(path, first, {"run": 1})
    real_save = torch.save

    def crashing_save(obj, f, *args, **kwargs):
        f.write(b"PK\x03\x04 half a checkpoint")
        raise RuntimeError("simulated crash while writing")

    monkeypatch.setattr(torch, "save", crashing_save)
    with pytest.raises(RuntimeError, match="simulated crash"):
        save_checkpoint(path, make_networks("moral", 2), {"run": 2})
    monkeypatch.setattr(torch, "save", real_save)
    assert sorted(os.listdir(tmp_path)) == ["model.pt"]
    loaded, config, _ = load_checkpoint(path, "moral")
    assert config == {"run": 1}
    assert torch.equal(loaded.state_dict()["actor_critic.actor.mlp.layers.0.weight"],
                       first.state_dict()["actor_critic.actor.mlp.layers.0.weight"])


def test_wrong_variant_is_refused_naming_the_differences(tmp_path):
    path = save_checkpoint(tmp_path / "blind.pt", make_networks("moral_blind", 0), {})
    with pytest.raises(CheckpointError) as error:
        load_checkpoint(path, expected_variant="ppal")
    message = str(error.value)
    assert "checkpoint variant 'moral_blind' but 'ppal' was asked for" in message
    assert "actor input 77 vs 185" in message and "critic input 113 vs 221" in message
    networks, _, _ = load_checkpoint(path)  # no expectation: whatever the file is
    assert networks.variant_name == "moral_blind"


def test_a_missing_checkpoint_is_a_clear_error_not_a_traceback(tmp_path, capsys):
    with pytest.raises(CheckpointError, match="no_such.pt: no such checkpoint file"):
        load_checkpoint(tmp_path / "no_such.pt")
    from diagrams.cli import main

    assert main(["simulate", "--variant", "moral", "--checkpoint", str(tmp_path / "no_such.pt")]) == 2
    assert "no such checkpoint file" in capsys.readouterr().err


def _tamper(path, change):
    payload = torch.load(path, weights_only=True)
    change(payload)
    torch.save(payload, path)


def test_tampered_sizes_are_refused(tmp_path):
    path = save_checkpoint(tmp_path / "ppal.pt", make_networks("ppal", 0), {})
    _tamper(path, lambda p: p["layer_sizes"]["actor"].__setitem__(0, 77))
    with pytest.raises(CheckpointError, match="differ from what variant 'ppal' implies: actor input 77 vs 185"):
        load_checkpoint(path, "ppal")


def test_tampered_hidden_sizes_are_refused(tmp_path):
    path = save_checkpoint(tmp_path / "ppal.pt", make_networks("ppal", 0), {})
    _tamper(path, lambda p: p["layer_sizes"].__setitem__("estimator", [270, 256, 64, 20]))
    with pytest.raises(CheckpointError, match=r"estimator hidden \[256, 64\] vs \[512, 256, 64\]"):
        load_checkpoint(path)


def test_tampered_tensor_shapes_are_refused(tmp_path):
    path = save_checkpoint(tmp_path / "ppal.pt", make_networks("ppal", 0), {})
    key = "actor_critic.actor.mlp.layers.0.weight"
    _tamper(path, lambda p: p["state_dict"].__setitem__(key, torch.zeros(512, 77)))
    with pytest.raises(CheckpointError, match=rf"{key} shape \(512, 77\) vs \(512, 185\)"):
        load_checkpoint(path, "ppal")


def test_unreadable_file_and_non_plain_config_are_refused(tmp_path):
    garbage = tmp_path / "garbage.pt"
    garbage.write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match="not a readable checkpoint"):
        load_checkpoint(garbage)
    with pytest.raises(CheckpointError, match="config must be plain data"):
        save_checkpoint(tmp_path / "x.pt", make_networks("moral", 0), {"terrain": object()})
    assert not any(p.name.startswith(".x.pt") for p in tmp_path.iterdir())


def test_systems_use_the_faster_numpy_precision():
    # benchmarks/network_latency.py: float32 numpy has about half the batch-1 latency of float64 and torch.
    assert checkpoint.INFERENCE_DTYPE == np.float32
