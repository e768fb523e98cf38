"""One discrete MultibodyPlant holding several robots, each on its own tile of a TerrainWorld.

The physics half of :class:`training.vector_env.VectorEnv`: it builds the
plant, moves robots, sets their PD targets, advances, and reads back what the
observations and rewards need for all its robots at once (states, foot and
termination contacts, shank poses and velocities, terrain heights).

Why several small plants rather than one: Drake's SAP solver iterates a plant's
contact problem until all of it has converged, so in one plant of K robots
every robot pays for the worst one's iterations. Measured with a rollout
worker of 48 sampled robots under the stage-5 MorAL+ policy (action std 0.4),
the same worlds and seeds, per sample: 0.87-1.02 ms with 1 robot per plant,
0.74-0.87 ms with 2, 0.87-0.93 with 4, 0.91-1.05 with 8, 1.14-1.20 with 16,
1.65-1.78 with 48 (benchmarks/README.md). One robot per plant loses again to
the fixed cost of each plant's calls.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.geometry import CollisionFilterDeclaration, GeometrySet
from pydrake.multibody.plant import AddMultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from diagrams.plant_setup import RobotIndices, add_morphology, nominal_positions
from diagrams.simulation import _plant_config
from models.kinematics import nominal_standing_height
from models.morphology import LEG_NAMES
from models.terrain.world import RUNOUT, TerrainWorld

NUM_JOINTS = 12
NUM_FEET = len(LEG_NAMES)
MIN_TILE_PITCH = 24.0
"""Side (m) of each robot's square of ground at least: a flat-ground robot random-walks a few metres in
an episode, and leaving its plant's grid drops it off that world's edge (a fall)."""


class RobotGroupPlant:
    """Robots ``morphologies[i]`` on tiles ``terrains[i]`` of one TerrainWorld, in one plant.

    Robots never collide with each other (a collision filter), so each one's physics is that of a
    robot alone on its tile. Model instances are renamed ``<name>_env<i>`` (names must be unique).
    """

    def __init__(self, morphologies: list, terrains: list, simulation_config, first_index: int = 0):
        tiles = list(terrains)
        need = 2 * (max(t.footprint_half_extent() for t in tiles) + RUNOUT)
        self.terrain = TerrainWorld(tiles, pitch=max(need, MIN_TILE_PITCH))
        self.time_step = simulation_config.time_step
        self.spawn_clearance = simulation_config.spawn_clearance
        builder = DiagramBuilder()
        plant, scene_graph = AddMultibodyPlant(_plant_config(simulation_config), builder)
        self.morphologies = [dataclasses.replace(m, name=f"{m.name}_env{first_index + i}")
                             for i, m in enumerate(morphologies)]
        self.instances = [add_morphology(plant, m) for m in self.morphologies]
        self.terrain.add_to_plant(plant)
        plant.Finalize()
        indices = [RobotIndices.of(plant, scene_graph, i) for i in self.instances]
        manager = scene_graph.collision_filter_manager()
        for i in range(len(indices) - 1):
            others = [g for ix in indices[i + 1:] for g in ix.robot_geometry_ids]
            manager.Apply(CollisionFilterDeclaration().ExcludeBetween(
                GeometrySet(list(indices[i].robot_geometry_ids)), GeometrySet(others)))
        diagram = builder.Build()
        self.plant, self._diagram = plant, diagram
        self.simulator = Simulator(diagram)
        self.simulator.Initialize()
        self.physics_steps = 0  # the Simulator advances on the exact grid n * time_step
        root = self.simulator.get_mutable_context()
        self.context = plant.GetMyMutableContextFromRoot(root)
        self._query_port = scene_graph.get_query_output_port()
        self._sg_context = scene_graph.GetMyContextFromRoot(root)
        self._desired_ports = [plant.get_desired_state_input_port(i) for i in self.instances]
        self._poses_port = plant.get_body_poses_output_port()
        self._velocities_port = plant.get_body_spatial_velocities_output_port()
        nq, nv = plant.num_positions(), plant.num_velocities()
        self._nq = nq
        self._qi = np.array([plant.GetPositionsFromArray(i, np.arange(nq, dtype=float)) for i in self.instances]).astype(int)
        self._vi = np.array([plant.GetVelocitiesFromArray(i, np.arange(nv, dtype=float)) for i in self.instances]).astype(int)
        self._shanks = [[int(b) for b in ix.shank_body_indices] for ix in indices]
        # Contact classification: geometry id -> (robot, leg), leg -1 for a robot geometry that is no foot.
        self._geometry = {}
        for i, ix in enumerate(indices):
            for g in ix.robot_geometry_ids:
                self._geometry[g] = (i, -1)
            for leg, g in enumerate(ix.foot_geometry_by_leg):
                self._geometry[g] = (i, leg)

    def __len__(self) -> int:
        return len(self.instances)

    # --- writing ---------------------------------------------------------------------------------
    def spawn_positions(self, i: int) -> np.ndarray:
        """Positions (19) of robot i at its nominal pose over its tile's spawn point (as
        SimulationDiagram.spawn_positions)."""
        xy = self.terrain.tile_spawn_xy(i)
        ground = float(self.terrain.height(xy.reshape(1, 2))[0])
        m = self.morphologies[i]
        return nominal_positions(m, [xy[0], xy[1], ground + nominal_standing_height(m) + self.spawn_clearance])

    def place(self, i: int, positions: np.ndarray) -> None:
        """Robot i at `positions`, at rest."""
        instance = self.instances[i]
        self.plant.SetPositions(self.context, instance, positions)
        self.plant.SetVelocities(self.context, instance, np.zeros(self.plant.num_velocities(instance)))

    def set_targets(self, q_des: np.ndarray) -> None:
        """PD targets (len, 12) of every robot (desired joint velocities 0)."""
        zeros = np.zeros(NUM_JOINTS)
        for port, target in zip(self._desired_ports, q_des):
            port.FixValue(self.context, np.concatenate([target, zeros]))

    def advance(self, steps: int) -> None:
        """Advance `steps` physics steps (n * time_step, not time + time_step: accumulated rounding
        would move the boundary off the plant's step grid)."""
        self.physics_steps += steps
        self.simulator.AdvanceTo(self.physics_steps * self.time_step)

    # --- reading ---------------------------------------------------------------------------------
    def robot_states(self) -> np.ndarray:
        """(len, 37): each robot's plant state in the layout of its state output port."""
        x = self.plant.GetPositionsAndVelocities(self.context)
        return np.concatenate([x[:self._nq][self._qi], x[self._nq:][self._vi]], axis=1)

    def contacts(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(foot in ground contact (len, 4) bool, non-foot ground contacts (len,), self-collision pairs
        (len,)), classified as systems.contacts.summarize_contacts does."""
        n = len(self)
        feet, non_foot, self_pairs = np.zeros((n, NUM_FEET), bool), np.zeros(n, int), np.zeros(n, int)
        lookup = self._geometry.get
        for pair in self._query_port.Eval(self._sg_context).ComputePointPairPenetration():
            a, b = lookup(pair.id_A), lookup(pair.id_B)
            if a is not None and b is not None:
                if a[0] == b[0]:
                    self_pairs[a[0]] += 1
                continue
            robot = a if a is not None else b
            if robot is None:
                continue
            if robot[1] >= 0:
                feet[robot[0], robot[1]] = True
            else:
                non_foot[robot[0]] += 1
        return feet, non_foot, self_pairs

    def shank_poses(self) -> tuple[np.ndarray, np.ndarray]:
        """(R_WS (len, 4, 3, 3), p_WS (len, 4, 3)) of the shanks, legs in LEG_NAMES order."""
        poses = self._poses_port.Eval(self.context)
        R = np.array([[poses[b].rotation().matrix() for b in row] for row in self._shanks])
        p = np.array([[poses[b].translation() for b in row] for row in self._shanks])
        return R, p

    def shank_velocities(self) -> tuple[np.ndarray, np.ndarray]:
        """(omega_WS (len, 4, 3), v_WS (len, 4, 3)) of the shank frames' origins, in the world."""
        spatial = self._velocities_port.Eval(self.context)
        w = np.array([[spatial[b].rotational() for b in row] for row in self._shanks])
        v = np.array([[spatial[b].translational() for b in row] for row in self._shanks])
        return w, v
