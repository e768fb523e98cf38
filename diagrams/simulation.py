"""The simulation Diagram: a sampled morphology on a terrain with joint PD at the physics rate.

Exported ports (stable names; the controller and hardware Diagrams use the same):

- input ``joint_position_command`` (12): PD targets q_des in JOINT_NAMES order.
- input ``joint_torque_feedforward`` (12): added to the PD torque (optional; 0 when unconnected).
- with ``SimulationConfig.pd_in_plant = False`` instead: input ``joint_torques`` (12), the
  torque-controlled plant's actuation.
- output ``robot_state`` (37): the robot's plant state — base quaternion wxyz (4), base
  position (3), joint positions (12), base angular velocity in world (3), base linear
  velocity in world (3), joint velocities (12).
- output ``contact_results``: the plant's ContactResults.
- output ``query_object``: SceneGraph's QueryObject.
- output ``body_poses``: poses of all plant bodies.
- output ``body_spatial_velocities``: spatial velocities (in world) of all plant bodies.

The plant is discrete (SAP family solver, default approximation "lagged": point-contact
feet sink about 0.1 mm instead of 5-7 mm with "sap"; DESIGN.md).
"""


from dataclasses import dataclass

import numpy as np
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import MatrixGain

from diagrams.plant_setup import RobotIndices, add_morphology, nominal_positions
from models.kinematics import nominal_standing_height
from models.morphology import NUM_JOINTS, Morphology
from models.terrain.base import FlatTerrain, Terrain

CONTACT_APPROXIMATIONS = ("lagged", "similar", "sap")
CONTACT_MODELS = ("point", "hydroelastic_with_fallback", "hydroelastic")


@dataclass(kw_only=True)
class SimulationConfig:
    """Physics settings of a simulation Diagram."""

    time_step: float = 0.005
    """Physics step of the discrete plant, s (0 < time_step <= 0.02). The shipped MorAL_blind, MorAL
    and PPAL trained at this 5 ms, the shipped MorAL+ at 1 ms, and the named training configs
    (training/configs/{moral,moral_blind,moral_plus,ppal}.yaml) train at 1 ms: the 5 ms MorAL+ and
    PPAL gaits stop walking at 1-2 ms, i.e. they depend on this step's numerics, while MorAL's,
    MorAL_blind's and the 1 ms MorAL+'s do not (benchmarks/time_step_convergence.py). A checkpoint
    records the step it trained at (its config's env.simulation.time_step), and `ppal simulate`,
    `ppal evaluate` and `ppal export --evaluate` run it there unless told otherwise
    (systems/checkpoint.py:checkpoint_time_step)."""
    control_period: float = 0.01
    """Controller period, s (100 Hz in the paper); a multiple of time_step."""
    contact_model: str = "point"
    """Drake contact model: point, hydroelastic_with_fallback or hydroelastic."""
    discrete_contact_approximation: str = "lagged"
    """SAP-family approximation: lagged, similar or sap (TAMSI is deprecated in Drake)."""
    spawn_clearance: float = 0.002
    """Gap between the lowest foot and the ground at spawn, m."""
    use_sampled_output_ports: bool = False
    """Drake's MultibodyPlant.SetUseSampledOutputPorts. False (ours; Drake's default is True): the plant
    steps in a discrete update, simultaneous with the controller's periodic updates, so a controller
    tick at t reads the plant state x(t) - the state a caller reads between steps. With sampled ports
    the plant steps in an unrestricted update, which Drake runs *before* the discrete updates of the
    same instant: the controller ticking at t then reads x(t + time_step), and observations read
    between steps disagree with what the controller saw (measured: every tick)."""
    pd_in_plant: bool = True
    """Run the joint PD inside the plant at the physics rate (the fast default). False: the plant is
    torque controlled through the ``joint_torques`` input (for the JointPdController or
    ActuatorNetwork LeafSystems)."""

    def __post_init__(self):
        if not (np.isfinite(self.time_step) and 0 < self.time_step <= 0.02):
            raise ValueError(f"time_step: must be in (0, 0.02] s, got {self.time_step!r}")
        ratio = self.control_period / self.time_step
        if not (np.isfinite(ratio) and ratio >= 1 and abs(ratio - round(ratio)) < 1e-9):
            raise ValueError(
                f"control_period: must be a positive multiple of time_step ({self.time_step}), got {self.control_period!r}"
            )
        if self.contact_model not in CONTACT_MODELS:
            raise ValueError(f"contact_model: must be one of {CONTACT_MODELS}, got {self.contact_model!r}")
        if self.discrete_contact_approximation not in CONTACT_APPROXIMATIONS:
            raise ValueError(
                f"discrete_contact_approximation: must be one of {CONTACT_APPROXIMATIONS}, "
                f"got {self.discrete_contact_approximation!r}"
            )
        if not (np.isfinite(self.spawn_clearance) and 0 <= self.spawn_clearance <= 0.1):
            raise ValueError(f"spawn_clearance: must be in [0, 0.1] m, got {self.spawn_clearance!r}")


@dataclass
class SimulationDiagram:
    """What `make_simulation_diagram` returns: the Diagram and handles into it."""

    diagram: object
    plant: object
    scene_graph: object
    model_instance: object
    morphology: Morphology
    terrain: Terrain
    config: SimulationConfig
    indices: RobotIndices
    meshcat_visualizer: object = None

    def spawn_positions(self, xy=None) -> np.ndarray:
        """Robot positions (19) at the nominal pose over world point `xy` (default: the terrain's spawn
        point; a TerrainWorld tile's `tile_spawn_xy(i)` for a tile reset)."""
        xy = self.terrain.spawn_xy() if xy is None else np.asarray(xy, float)
        ground = float(self.terrain.height(xy.reshape(1, 2))[0])
        z = ground + nominal_standing_height(self.morphology) + self.config.spawn_clearance
        return nominal_positions(self.morphology, [xy[0], xy[1], z])

    def set_spawn_state(self, root_context, positions: np.ndarray | None = None) -> None:
        """Put the robot at `positions` (default: the spawn pose) at rest.

        `root_context` is the root of any Diagram that contains this simulation Diagram.
        """
        plant_context = self.plant.GetMyMutableContextFromRoot(root_context)
        self.plant.SetPositions(plant_context, self.model_instance,
                                self.spawn_positions() if positions is None else positions)
        self.plant.SetVelocities(plant_context, self.model_instance, np.zeros(self.plant.num_velocities(self.model_instance)))


def _plant_config(config: SimulationConfig) -> MultibodyPlantConfig:
    return MultibodyPlantConfig(
        time_step=config.time_step,
        contact_model=config.contact_model,
        discrete_contact_approximation=config.discrete_contact_approximation,
        use_sampled_output_ports=config.use_sampled_output_ports,
    )


def make_simulation_diagram(
    morphology: Morphology,
    config: SimulationConfig | None = None,
    terrain: Terrain | None = None,
    meshcat=None,
) -> SimulationDiagram:
    """Build the simulation Diagram of `morphology` on `terrain` (default: flat ground)."""
    config = SimulationConfig() if config is None else config
    terrain = FlatTerrain() if terrain is None else terrain
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(_plant_config(config), builder)
    instance = add_morphology(plant, morphology, pd_in_plant=config.pd_in_plant)
    terrain.add_to_plant(plant)
    plant.Finalize()

    if config.pd_in_plant:
        # q_des -> desired state [q_des, 0]: the PD's derivative term then damps q-dot.
        to_desired_state = builder.AddSystem(
            MatrixGain(np.vstack([np.eye(NUM_JOINTS), np.zeros((NUM_JOINTS, NUM_JOINTS))])))
        to_desired_state.set_name("joint_position_command_to_desired_state")
        builder.Connect(to_desired_state.get_output_port(), plant.get_desired_state_input_port(instance))
        builder.ExportInput(to_desired_state.get_input_port(), "joint_position_command")
        builder.ExportInput(plant.get_actuation_input_port(instance), "joint_torque_feedforward")
    else:
        builder.ExportInput(plant.get_actuation_input_port(instance), "joint_torques")
    builder.ExportOutput(plant.get_state_output_port(instance), "robot_state")
    builder.ExportOutput(plant.get_contact_results_output_port(), "contact_results")
    builder.ExportOutput(scene_graph.get_query_output_port(), "query_object")
    builder.ExportOutput(plant.get_body_poses_output_port(), "body_poses")
    builder.ExportOutput(plant.get_body_spatial_velocities_output_port(), "body_spatial_velocities")

    visualizer = None
    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams, Role

        params = MeshcatVisualizerParams(role=Role.kIllustration, publish_period=1 / 32)
        visualizer = MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat, params)

    diagram = builder.Build()
    diagram.set_name(f"simulation_{morphology.name}_{terrain.name}")
    return SimulationDiagram(
        diagram=diagram,
        plant=plant,
        scene_graph=scene_graph,
        model_instance=instance,
        morphology=morphology,
        terrain=terrain,
        config=config,
        indices=RobotIndices.of(plant, scene_graph, instance),
        meshcat_visualizer=visualizer,
    )
