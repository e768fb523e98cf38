"""The training run's configuration: one dataclass tree, loadable from YAML with pydrake's yaml_load_typed.

Defaults are the paper's. ``training/configs/<name>.yaml`` hold the variants
(``moral``, ``moral_blind``, ``moral_plus``, ``ppal``) and ``smoke``; a YAML file
only needs the fields it changes. A run writes the fully resolved config to
``RUN_DIR/config.yaml`` and resumes from it.
"""


import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from diagrams.simulation import SimulationConfig
from models.reference_robots import REFERENCE_ROBOTS, TRAINING_ROBOTS
from models.terrain.factory import TERRAIN_KINDS
from systems.heightmap_sensor import HeightmapSensorConfig
from systems.policy import check_noise_correlation
from systems.reward_terms import RewardWeights
from systems.variants import VARIANTS
from systems.velocity_command_source import CommandRanges
from training.curriculum import RobotCurriculumConfig, TerrainCurriculumConfig
from training.curriculum.penalties import PenaltyCurriculumConfig
from training.ppo import PPOConfig

CONFIG_DIR = Path(__file__).parent / "configs"
BACKENDS = ("process", "ray")


@dataclass(kw_only=True)
class EnvConfig:
    """What the environments simulate."""

    variant: str = "ppal"
    """Controller variant: moral, moral_blind, moral_plus or ppal."""
    robots: list[str] = field(default_factory=lambda: list(TRAINING_ROBOTS))
    """Reference robots the morphologies are sampled around (MorAL: a1 only)."""
    terrain_kinds: list[str] = field(default_factory=lambda: list(TERRAIN_KINDS))
    """Terrain families drawn (the paper's lottery, flat 10 % / others 30 %, renormalised over these)."""
    terrain_weights: dict[str, float] = field(default_factory=dict)
    """Relative weights of the terrain families in the lottery, replacing the paper's (flat 0.1, slope /
    stairs / hilly 0.3): empty keeps the paper's; otherwise one non-negative weight per kind of
    ``terrain_kinds``, renormalised over them (ours: e.g. a larger flat share for a terrain controller
    that is also judged on flat ground; docs/training.md, "On terrain", says what 40 % did)."""
    episode_length_s: float = 20.0
    """Episode time limit, s; reaching it is a time-out (bootstrapped), not a failure."""
    rebuild_period_s: float = 20.0
    """Simulated seconds a slot keeps its morphology and terrain before the next episode builds a new
    draw (the paper's N_traj; building costs 0.01-3 s, a reset 0.2 ms)."""
    simulation: SimulationConfig = field(default_factory=SimulationConfig)
    """Physics settings (time step, contact)."""
    commands: CommandRanges = field(default_factory=CommandRanges)
    """Velocity command ranges and resampling."""
    joint_controller: str = "plant_pd"
    """plant_pd (fast), pd (JointPdController LeafSystem) or actuator_net."""
    admission: bool = True
    """Screen new robot configurations with the 2 s stand test (diagrams/admission.py)."""
    vectorized: bool = True
    """Step each worker's environments together, a few robots to a plant, with the controller and reward
    computed in numpy over all of them (training/vector_env.py: the same observations, actions and
    rewards as the TrainingLoop Diagram, 2x faster); False runs one TrainingLoop Diagram per environment
    (training/env.py), which the pd and actuator_net joint controllers and hydroelastic contact need. All
    of a worker's worlds are redrawn together every max(rebuild_period_s, episode_length_s)."""
    robots_per_plant: int = 2
    """Robots sharing one plant when vectorized (>= 1; training/vector_plant.py says why not all)."""
    terminate_on_posture: bool = False
    """Also end an episode as a fall (with the termination penalty) when the base drops below half (or
    ``posture_min_height``) of its nominal standing height above the terrain under it or tilts over 30
    degrees: the fall rule of the evaluations and ``ppal simulate`` (diagrams/monitor.py). False is the
    paper's rule, which ends episodes on non-foot ground contact and self-collision only, so a gait that
    dips below half height and recovers is never a fall in training (MorAL's bound, docs/training.md)."""
    heightmap_noise: list[float] = field(default_factory=lambda: [0.02, 0.1])
    """Range [lo, hi] of the scan noise scale s, m, drawn per episode: the heightmap sensor adds U(-s, s)
    to every point of the actor's scan Hn (ppal; the critic's H is noise-free), in 0 <= lo <= hi <= 0.5.
    The paper's U(0.02, 0.1) by default; ours: a narrower range, so that steps of a few cm are not
    buried under noise as large as they are (docs/training.md, "On terrain"). The evaluations keep
    their own noise (``ppal evaluate``'s protocols)."""
    posture_min_height: float = 0.5
    """With ``terminate_on_posture``: the base height, as a fraction of the nominal standing height,
    below which an episode ends, in (0, 1). 0.5 is the evaluations' line; a higher one trains a margin
    above it (the evaluations do not move)."""

    def __post_init__(self):
        if self.variant not in VARIANTS:
            raise ValueError(f"env.variant: must be one of {tuple(VARIANTS)}, got {self.variant!r}")
        bad = [r for r in self.robots if r not in REFERENCE_ROBOTS]
        if not self.robots or bad or len(set(self.robots)) != len(self.robots):
            raise ValueError(f"env.robots: distinct names from {tuple(REFERENCE_ROBOTS)}, got {self.robots!r}")
        bad = [k for k in self.terrain_kinds if k not in TERRAIN_KINDS]
        if not self.terrain_kinds or bad or len(set(self.terrain_kinds)) != len(self.terrain_kinds):
            raise ValueError(f"env.terrain_kinds: distinct kinds from {TERRAIN_KINDS}, got {self.terrain_kinds!r}")
        self._check_terrain_weights()
        if not (math.isfinite(self.episode_length_s) and self.episode_length_s >= self.simulation.control_period):
            raise ValueError(f"env.episode_length_s: must be >= one control period, got {self.episode_length_s!r}")
        if not self.rebuild_period_s >= 0:
            raise ValueError(f"env.rebuild_period_s: must be >= 0, got {self.rebuild_period_s!r}")
        if self.joint_controller not in ("plant_pd", "pd", "actuator_net"):
            raise ValueError(f"env.joint_controller: must be plant_pd, pd or actuator_net, got {self.joint_controller!r}")
        if self.vectorized and self.joint_controller != "plant_pd":
            raise ValueError(f"env.joint_controller: env.vectorized runs the plant PD only (plant_pd), "
                             f"got {self.joint_controller!r}; set env.vectorized: false for it")
        if self.vectorized and self.simulation.contact_model != "point":
            raise ValueError(f"env.simulation.contact_model: env.vectorized needs point contact, "
                             f"got {self.simulation.contact_model!r}; set env.vectorized: false for it")
        if type(self.terminate_on_posture) is not bool:  # yaml_load_typed passes bools only; Python callers may not
            raise ValueError(f"env.terminate_on_posture: must be true or false, got {self.terminate_on_posture!r}")
        if not (isinstance(self.posture_min_height, (int, float)) and 0 < self.posture_min_height < 1):
            raise ValueError(f"env.posture_min_height: must be in (0, 1), got {self.posture_min_height!r}")
        self._check_heightmap_noise()
        if not (isinstance(self.robots_per_plant, int) and self.robots_per_plant >= 1):
            raise ValueError(f"env.robots_per_plant: must be an integer >= 1, got {self.robots_per_plant!r}")

    def heightmap_sensor(self) -> HeightmapSensorConfig:
        """The training sensor's settings: the paper's timing and latency, this config's scan noise."""
        return HeightmapSensorConfig(noise_scale_range=list(self.heightmap_noise))

    def _check_heightmap_noise(self) -> None:
        noise = self.heightmap_noise
        ok = (isinstance(noise, (list, tuple)) and len(noise) == 2
              and all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in noise))
        if not (ok and 0 <= noise[0] <= noise[1] <= 0.5):
            raise ValueError(f"env.heightmap_noise: must be [lo, hi] with 0 <= lo <= hi <= 0.5 m, got {noise!r}")

    def _check_terrain_weights(self) -> None:
        w = self.terrain_weights
        if not isinstance(w, dict):
            # A ValueError as every config error here: the CLI reports those as bad input (exit 2).
            raise ValueError(f"env.terrain_weights: expected a mapping from terrain kind to weight, got {w!r}")  # noqa: TRY004
        if not w:
            return
        if set(w) != set(self.terrain_kinds):
            raise ValueError(f"env.terrain_weights: one weight per kind of env.terrain_kinds "
                             f"{sorted(self.terrain_kinds)}, got {sorted(w)}")
        bad = {k: v for k, v in w.items()
               if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v >= 0)}
        if bad:
            raise ValueError(f"env.terrain_weights: weights must be finite and >= 0, got {bad}")
        if not sum(w.values()) > 0:
            raise ValueError(f"env.terrain_weights: at least one weight must be > 0, got {w}")


@dataclass(kw_only=True)
class RunnerConfig:
    """The loop around PPO: sizes, workers, checkpoints, logging."""

    num_envs: int = 450
    """Environments in total (the paper: 450), split evenly over the workers."""
    steps_per_env: int = 120
    """Control steps per environment per iteration (the paper: 120)."""
    iterations: int = 60000
    """Iterations to run in total (a resumed run continues up to this count)."""
    workers: int = 2
    """Rollout worker processes (or Ray actors)."""
    backend: str = "process"
    """'process' (multiprocessing on this machine) or 'ray'."""
    ray_address: str = ""
    """Ray cluster to join ('' starts a local Ray instance; 'auto' finds a running one)."""
    seed: int = 0
    """Seed of everything: networks, curricula, workers, PPO."""
    checkpoint_every: int = 50
    """Write a checkpoint every this many iterations (and at the end)."""
    keep_checkpoints: int = 5
    """How many of the newest checkpoints to keep."""
    keep_models_every: int = 0
    """Also keep the model file (not the optimiser state) of every checkpoint whose iteration is a multiple
    of this, when pruning would drop it: the members of a later `ppal export --average`; 0: none.
    A multiple of checkpoint_every. Prunes only, so a resumed run may change it."""
    action_std: float = 1.0
    """Fixed std of the Gaussian action (the paper: fixed; rsl_rl's init_noise_std 1.0)."""
    learn_action_std: bool = False
    """Train the action std instead of keeping it fixed."""
    action_noise_correlation: float = 0.0
    """Correlation rho in [0, 1) of the rollouts' action noise between consecutive control updates (ours):
    0 is rsl_rl's white Gaussian noise; above it the noise is a first-order autoregressive process of
    the same std (systems/policy.py:correlated_noise), correlation time -dt / ln rho (95 ms at 0.9 and
    100 Hz), so exploration tries whole leg motions instead of one-period jitter. PPO still scores
    each action by its per-step Gaussian likelihood (as colored-noise and gSDE exploration do)."""
    worker_timeout_s: float = 900.0
    """A worker that does not answer an iteration within this time is replaced."""
    max_worker_restarts: int = 20
    """Give up (raise) after this many worker replacements in one run."""
    init_checkpoint: str = ""
    """Start a new run from the networks (weights and normalisers) of this model checkpoint (a model_N.pt
    or a shipped policy.pt) with a fresh optimiser and curricula, and the action std of this config
    (runner.action_std); '' starts from freshly initialised networks."""
    init_widen_actor: bool = False
    """Let init_checkpoint be a blind-actor, perceptive-critic checkpoint (moral_plus, moral) for a ppal
    run: the actor's first layer gains the Hn inputs with zero weights, so it starts as exactly the
    blind actor, and their normaliser starts from the critic's statistics of H (training/warm_start.py).
    Without it a checkpoint of another variant is refused."""
    init_fresh_critic: bool = False
    """Take only the actor, the estimator and their normalisers from init_checkpoint; the critic and its
    normaliser start fresh (seeded by runner.seed). init_checkpoint may then be of any variant whose
    actor reads this run's actor input (moral_plus or moral for a moral_blind run: the same blind
    actor, a critic without the scan H; training/warm_start.py). Pair it with critic_warmup_iterations."""
    init_curricula: bool = False
    """Also continue the curricula of init_checkpoint's run (its state_N.pt beside model_N.pt: robot and
    terrain particles, SRs, the tracking scores since their last update), under this config's curriculum
    settings, instead of fresh draws; the robots, terrain kinds and filter sizes must match. A stage
    that changes a curriculum rule then acts on the configurations its predecessor reached, not on
    the SR_0 draws that every new stage would otherwise spend its first updates leaving."""
    critic_warmup_iterations: int = 0
    """The first this many iterations of a run fit only the critic (and the estimator): the actor does
    not move (training/ppo.py:update critic_only), so a fresh critic's arbitrary first advantages do not
    steer a trained actor. Counted from the run's first iteration; a resumed run past it is unaffected."""
    tensorboard: bool = True
    """Write TensorBoard scalars next to metrics.jsonl."""
    progress: bool = True
    """Show a console progress bar (stderr)."""
    mean_probe_every: int = 0
    """Every this many iterations, roll out the policy mean (no action noise: what evaluation and
    deployment execute) and log policy_mean/* metrics (training/mean_probe.py); 0: never. The
    tracking/ metrics are measured under the exploration noise, which can walk for a policy whose mean
    stands. Observes only, so a resumed run may change it."""
    keep_best: bool = True
    """With mean_probe_every: also checkpoint the iteration of the best-scoring probe and keep it from
    pruning (checkpoints/best.json; training/best_checkpoint.py), so a peak of the policy mean survives
    the iterations after it. A run resumed from a config.yaml written before this option has it on."""
    mean_probe_envs: int = 48
    """Environments of a policy-mean probe, drawn from the curricula as they stand."""
    mean_probe_seconds: float = 4.0
    """Simulated seconds of a policy-mean probe."""

    def __post_init__(self):
        for name, lo in (("num_envs", 1), ("steps_per_env", 1), ("iterations", 0), ("workers", 1),
                         ("checkpoint_every", 1), ("keep_checkpoints", 1), ("keep_models_every", 0),
                         ("max_worker_restarts", 0), ("seed", 0),
                         ("mean_probe_every", 0), ("mean_probe_envs", 1), ("critic_warmup_iterations", 0)):
            value = getattr(self, name)
            if not (isinstance(value, int) and value >= lo):
                raise ValueError(f"runner.{name}: must be an integer >= {lo}, got {value!r}")
        if self.keep_models_every % self.checkpoint_every:
            raise ValueError(f"runner.keep_models_every: must be 0 or a multiple of runner.checkpoint_every "
                             f"({self.checkpoint_every}), got {self.keep_models_every}")
        if self.workers > self.num_envs:
            raise ValueError(f"runner.workers: must be <= num_envs ({self.num_envs}), got {self.workers}")
        if self.backend not in BACKENDS:
            raise ValueError(f"runner.backend: must be one of {BACKENDS}, got {self.backend!r}")
        if not (math.isfinite(self.action_std) and 0 < self.action_std <= 5):
            raise ValueError(f"runner.action_std: must be in (0, 5], got {self.action_std!r}")
        check_noise_correlation(self.action_noise_correlation, "runner.action_noise_correlation")
        if self.init_widen_actor and not self.init_checkpoint:
            raise ValueError("runner.init_widen_actor: needs runner.init_checkpoint (the blind checkpoint to widen)")
        if self.init_fresh_critic and not self.init_checkpoint:
            raise ValueError("runner.init_fresh_critic: needs runner.init_checkpoint (the checkpoint whose actor to take)")
        if self.init_curricula and not self.init_checkpoint:
            raise ValueError("runner.init_curricula: needs runner.init_checkpoint (the run checkpoint whose "
                             "curricula to continue)")
        if self.init_fresh_critic and self.init_widen_actor:
            raise ValueError("runner.init_fresh_critic: cannot be combined with runner.init_widen_actor (the widening "
                             "keeps the source's critic); set one of them")
        if not self.worker_timeout_s > 0:
            raise ValueError(f"runner.worker_timeout_s: must be > 0, got {self.worker_timeout_s!r}")
        if not (math.isfinite(self.mean_probe_seconds) and 0 < self.mean_probe_seconds <= 60):
            raise ValueError(f"runner.mean_probe_seconds: must be in (0, 60], got {self.mean_probe_seconds!r}")


@dataclass(kw_only=True)
class TrainConfig:
    """Everything a training run needs; its YAML form is the run's record."""

    name: str = "ppal"
    """Run name (the run directory defaults to runs/<name>_<time>)."""
    env: EnvConfig = field(default_factory=EnvConfig)
    ppo: PPOConfig = field(default_factory=PPOConfig)
    runner: RunnerConfig = field(default_factory=RunnerConfig)
    rewards: RewardWeights = field(default_factory=RewardWeights)
    robot_curriculum: RobotCurriculumConfig = field(default_factory=RobotCurriculumConfig)
    terrain_curriculum: TerrainCurriculumConfig = field(default_factory=TerrainCurriculumConfig)
    penalty_curriculum: PenaltyCurriculumConfig = field(default_factory=PenaltyCurriculumConfig)
    """k_c on the penalty terms (off by default, the paper); see training/curriculum/penalties.py."""


def load_config(path) -> TrainConfig:
    """A TrainConfig from YAML (missing fields take their defaults); errors name the field."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"config: no such file {path}")
    try:
        config = yaml_load_typed(schema=TrainConfig, filename=str(path))
    except RuntimeError as error:  # pydrake reports unknown keys and type mismatches as RuntimeError
        raise ValueError(f"config {path}: {error}") from None
    validate(config)
    return config


def validate(config) -> None:
    """Re-run every dataclass's checks: yaml_load_typed and dataclasses.replace-free edits set fields
    after construction, so __post_init__ alone would not see loaded values."""
    for f in dataclasses.fields(config):
        value = getattr(config, f.name)
        if dataclasses.is_dataclass(value):
            validate(value)
    check = getattr(config, "__post_init__", None)
    if check is not None:
        check()


def named_config(name: str) -> TrainConfig:
    """One of the shipped configs (training/configs/<name>.yaml)."""
    path = CONFIG_DIR / f"{name}.yaml"
    if not path.is_file():
        known = sorted(p.stem for p in CONFIG_DIR.glob("*.yaml"))
        raise ValueError(f"--config: unknown config {name!r}; shipped configs: {', '.join(known)}")
    return load_config(path)


def dump_config(config: TrainConfig) -> str:
    return yaml_dump_typed(config)


def save_config(config: TrainConfig, path) -> None:
    Path(path).write_text(dump_config(config))


def config_to_dict(config: TrainConfig) -> dict:
    """Plain data (for checkpoints and worker recipes)."""
    return dataclasses.asdict(config)


def config_from_dict(data: dict) -> TrainConfig:
    config = yaml_load_typed(schema=TrainConfig, data=yaml.safe_dump(data))
    validate(config)
    return config


def resume_config(run_dir) -> TrainConfig:
    """The config a run directory started with (RUN_DIR/config.yaml), which ``--resume`` keeps."""
    path = Path(run_dir) / "config.yaml"
    if not path.is_file():
        raise ValueError(f"--resume: {run_dir} has no config.yaml (not a run directory)")
    return load_config(path)
