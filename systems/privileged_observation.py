"""PrivilegedObservation: the critic's input o^v, read from simulation truth.

o^v = [v (3), o^h (45), q^n (12), o_m (17), foot contacts (4), foot friction mu (4),
       foot heights in the base frame (4), k_PD (24: K_p 12 then K_d 12), H (108)]
= 221 for a perceptive critic, 113 without H (blind critic).

- v: true base linear velocity expressed in the base frame.
- foot contacts: 1 where the foot sphere touches the ground (from the plant's contact
  results, by collision geometry), else 0; legs in LF, RF, LH, RH order.
- foot friction: the terrain's friction coefficient under each foot.
- foot heights in base frame: the z coordinate of each foot sphere's centre in the
  base frame minus its radius (the sole along base z), as the paper states it.
- o_m, q^n, k_PD: the true morphology of this episode.

Simulation-only: the actor never reads this system.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import BasicVector, LeafSystem

from models.descriptor import descriptor
from models.morphology import LEG_NAMES
from systems.contacts import foot_centers_world, foot_contacts, summarize_contacts
from systems.proprioception import ROBOT_STATE_SIZE, quaternion_to_rotation
from systems.variants import HEIGHTMAP_SIZE, PROPRIO_OBS_SIZE


class PrivilegedObservation(LeafSystem):
    """Critic observation o^v from the plant state, contacts, body poses and the scan H.

    .. pydrake_system::

        name: PrivilegedObservation
        input_ports:
        - robot_state
        - observation
        - body_poses
        - contact_results
        - heightmap (perceptive critic only)
        output_ports:
        - critic_observation
    """

    def __init__(self, morphology, terrain, indices, include_heightmap: bool):
        super().__init__()
        self._terrain = terrain
        self._indices = indices
        self._static = {
            "nominal_q": np.asarray(morphology.nominal_q, float),
            "o_m": descriptor(morphology),
            "k_pd": np.concatenate([morphology.kp, morphology.kd]).astype(float),
        }
        self._foot_centers = np.array([morphology.foot_sphere_center(leg) for leg in LEG_NAMES])
        self._foot_radius = morphology.foot_radius
        self._include_heightmap = include_heightmap
        self.DeclareVectorInputPort("robot_state", ROBOT_STATE_SIZE)
        self.DeclareVectorInputPort("observation", PROPRIO_OBS_SIZE)
        self.DeclareAbstractInputPort("body_poses", AbstractValue.Make([RigidTransform()]))
        self.DeclareAbstractInputPort("contact_results", AbstractValue.Make(ContactResults()))
        if include_heightmap:
            self.DeclareVectorInputPort("heightmap", HEIGHTMAP_SIZE)
        size = 3 + PROPRIO_OBS_SIZE + 12 + 17 + 4 + 4 + 4 + 24 + (HEIGHTMAP_SIZE if include_heightmap else 0)
        self.DeclareVectorOutputPort("critic_observation", size, self.CalcCriticObservation)

    def CalcCriticObservation(self, context, output: BasicVector):
        x = self.GetInputPort("robot_state").Eval(context)
        R_WB = quaternion_to_rotation(x[0:4])
        v_B = R_WB.T @ x[22:25]
        feet_W = foot_centers_world(self.GetInputPort("body_poses").Eval(context), self._indices, self._foot_centers)
        feet_B_z = (R_WB.T @ (feet_W - x[4:7]).T)[2] - self._foot_radius
        summary = summarize_contacts(self.GetInputPort("contact_results").Eval(context), self._indices)
        contacts = foot_contacts(summary, self._indices).astype(float)
        friction = self._terrain.friction(feet_W[:, :2])
        parts = [v_B, self.GetInputPort("observation").Eval(context), self._static["nominal_q"], self._static["o_m"],
                 contacts, friction, feet_B_z, self._static["k_pd"]]
        if self._include_heightmap:
            parts.append(self.GetInputPort("heightmap").Eval(context))
        output.SetFromVector(np.concatenate(parts))
