"""The paper's reward as a Drake system: per-term rewards and the early-termination flag of each control step."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from models.kinematics import nominal_standing_height
from models.morphology import LEG_NAMES, NUM_JOINTS
from systems.contacts import foot_centers_world, foot_contacts, summarize_contacts
from systems.proprioception import ROBOT_STATE_SIZE, quaternion_to_rotation
from systems.reward_terms import REWARD_TERMS, RewardInputs, RewardWeights, compute_rewards

NUM_FEET = len(LEG_NAMES)


def swing_bookkeeping(in_contact: np.ndarray, was_in_contact: np.ndarray, swing_before: np.ndarray, dt: float,
                      min_swing: float, apex_before: np.ndarray) -> dict[str, np.ndarray]:
    """The air-time and swing-height terms' view of one control step of each foot.

    `swing_before` is the raw swing clock at the previous tick (time out of contact,
    0 in contact), `apex_before` the highest foot height of the swing so far, at the
    ticks (0 in contact; :func:`swing_apex_at_tick`). Contact flicker is not a swing: a
    loss of contact shorter than `min_swing` (RewardWeights.air_time_min_swing) neither
    ends in a scored touchdown nor counts as time in the air. Returns the scored
    ``swing_time``, ``first_contact`` (bool), and ``last_swing_duration`` and
    ``last_swing_apex`` (where first_contact).
    """
    threshold = min_swing - 1e-9
    swing_now = np.where(in_contact, 0.0, swing_before + dt)
    touchdown = in_contact & ~was_in_contact & (swing_before >= threshold)
    return {"swing_time": np.where(swing_now >= threshold, swing_now, 0.0), "first_contact": touchdown,
            "last_swing_duration": np.where(touchdown, swing_before + dt, 0.0),
            "last_swing_apex": np.where(touchdown, apex_before, 0.0)}


def swing_apex_at_tick(in_contact: np.ndarray, apex_before: np.ndarray, foot_height: np.ndarray) -> np.ndarray:
    """The swing apex stored at a control tick: 0 for a foot in contact, else the higher of the
    stored apex and the foot's height now."""
    return np.where(in_contact, 0.0, np.maximum(apex_before, foot_height))


class RewardSystem(LeafSystem):
    """The reward terms (the paper's 13, foot_clearance and swing_height) of the step that has just ended, and whether the episode must end.

    Timing: the periodic update at tick t (offset 0, ``control_period``) stores
    what the terms need from the past — q-dot_t, q_des_{t-1}, q_des_{t-2},
    the foot contacts, swing times and swing apexes at t. The outputs are direct
    feedthrough: evaluated at t + dt, before that tick's events, they combine
    the current plant state with the held q_des_t (the command executed over
    the step) and the stored past, so they score exactly the transition
    (s_t, a_t) -> s_{t+1}. At the first tick of an episode the stored past is
    the present (``primed`` = 0), so no spurious acceleration or action-rate
    penalty appears after a reset.

    The weighted terms come from :func:`systems.reward_terms.compute_rewards`
    (see there for the formulas and every choice where the paper is
    ambiguous). ``termination`` is 1 when a non-foot body touches the ground
    or the robot collides with itself (the paper's early-termination rule),
    else 0; the -0.2 penalty is added by whoever ends the episode.

    .. pydrake_system::

        name: RewardSystem
        input_ports:
        - robot_state
        - velocity_command
        - joint_position_command
        - joint_torques
        - body_poses
        - body_spatial_velocities
        - contact_results
        output_ports:
        - reward_terms
        - termination
        - foot_contact

    - ``robot_state`` (37): plant state of the robot (see diagrams/simulation.py).
    - ``velocity_command`` (3): v_x, v_y, omega_z desired.
    - ``joint_position_command`` (12): q_des held over the step.
    - ``joint_torques`` (12): torques applied over the step that just ended.
    - ``body_poses`` / ``body_spatial_velocities``: the plant's, for foot positions and slip.
    - ``contact_results``: the plant's ContactResults.
    - ``reward_terms`` (17): weighted (and dt-scaled) terms in ``REWARD_TERMS`` order.
    - ``termination`` (1): 1.0 on self-collision or non-foot ground contact.
    - ``foot_contact`` (4): 1.0 for each foot (LEG_NAMES order) touching the ground.
    """

    def __init__(self, morphology, terrain, indices, weights: RewardWeights | None = None,
                 control_period: float = 0.01):
        super().__init__()
        if not control_period > 0:
            raise ValueError(f"control_period: must be > 0, got {control_period!r}")
        self._weights = RewardWeights() if weights is None else weights
        self._dt = float(control_period)
        self._terrain = terrain
        self._indices = indices
        self._nominal_q = np.asarray(morphology.nominal_q, float)
        self._nominal_height = float(nominal_standing_height(morphology))
        self._foot_centers = np.array([morphology.foot_sphere_center(leg) for leg in LEG_NAMES])
        self._foot_radius = float(morphology.foot_radius)

        self._state_port = self.DeclareVectorInputPort("robot_state", ROBOT_STATE_SIZE)
        self._command_port = self.DeclareVectorInputPort("velocity_command", 3)
        self._q_des_port = self.DeclareVectorInputPort("joint_position_command", NUM_JOINTS)
        self._torque_port = self.DeclareVectorInputPort("joint_torques", NUM_JOINTS)
        self._poses_port = self.DeclareAbstractInputPort("body_poses", AbstractValue.Make([RigidTransform()]))
        self._velocities_port = self.DeclareAbstractInputPort(
            "body_spatial_velocities", AbstractValue.Make([SpatialVelocity()]))
        self._contacts_port = self.DeclareAbstractInputPort("contact_results", AbstractValue.Make(ContactResults()))

        # The past the terms need; see the class docstring for what is stored when.
        self._qd_prev = self.DeclareDiscreteState(NUM_JOINTS)
        self._q_des_prev = self.DeclareDiscreteState(NUM_JOINTS)
        self._q_des_prev2 = self.DeclareDiscreteState(NUM_JOINTS)
        self._contact_prev = self.DeclareDiscreteState(NUM_FEET)
        self._swing_time = self.DeclareDiscreteState(NUM_FEET)
        self._swing_apex = self.DeclareDiscreteState(NUM_FEET)
        self._primed = self.DeclareDiscreteState(1)
        self.DeclarePeriodicDiscreteUpdateEvent(self._dt, 0.0, self.DoStorePast)
        # Every output and the update classify the contacts: once per contact-results change.
        self._contacts_cache = self.DeclareCacheEntry(
            description="foot contacts (4) and the termination flag",
            value_producer=ValueProducer(allocate=lambda: AbstractValue.Make(np.zeros(NUM_FEET + 1)),
                                         calc=self.CalcContactSummary),
            prerequisites_of_calc={self._contacts_port.ticket()})
        # The outputs and the update both read the foot heights: once per body-poses change.
        self._foot_height_cache = self.DeclareCacheEntry(
            description="each foot's height above the terrain under it (4)",
            value_producer=ValueProducer(allocate=lambda: AbstractValue.Make(np.zeros(NUM_FEET)),
                                         calc=self.CalcFootHeights),
            prerequisites_of_calc={self._poses_port.ticket()})

        self.DeclareVectorOutputPort("reward_terms", len(REWARD_TERMS), self.CalcRewardTerms)
        self.DeclareVectorOutputPort("termination", 1, self.CalcTermination)
        self.DeclareVectorOutputPort("foot_contact", NUM_FEET, self.CalcFootContact)

    @property
    def weights(self) -> RewardWeights:
        return self._weights

    # --- helpers ------------------------------------------------------------------------------
    def CalcContactSummary(self, context, value) -> None:
        summary = summarize_contacts(self._contacts_port.Eval(context), self._indices)
        feet = foot_contacts(summary, self._indices).astype(float)
        value.set_value(np.append(feet, float(bool(summary.non_foot_ground) or bool(summary.self_collision))))

    def _foot_contact(self, context) -> np.ndarray:
        return self._contacts_cache.Eval(context)[:NUM_FEET]

    def _past(self, context) -> dict[str, np.ndarray]:
        """The stored past, or the present where nothing is stored yet (first tick of an episode)."""
        if context.get_discrete_state(self._primed).GetAtIndex(0) > 0:
            get = lambda i: context.get_discrete_state(i).get_value()
            return {"qd_prev": get(self._qd_prev), "q_des_prev": get(self._q_des_prev),
                    "q_des_prev2": get(self._q_des_prev2), "contact_prev": get(self._contact_prev),
                    "swing_time": get(self._swing_time), "swing_apex": get(self._swing_apex)}
        x = self._state_port.Eval(context)
        q_des = self._q_des_port.Eval(context)
        contact = self._foot_contact(context)
        return {"qd_prev": x[25:37], "q_des_prev": q_des, "q_des_prev2": q_des, "contact_prev": contact,
                "swing_time": np.zeros(NUM_FEET), "swing_apex": np.zeros(NUM_FEET)}

    def CalcFootHeights(self, context, value) -> None:
        """The bottom of each foot sphere above the terrain under its centre, (4,)."""
        poses = self._poses_port.Eval(context)
        p = foot_centers_world(poses, self._indices, self._foot_centers)
        value.set_value(p[:, 2] - self._terrain.height(p[:, :2]) - self._foot_radius)

    def _foot_velocities(self, context) -> np.ndarray:
        """The world xy velocity of each foot sphere's centre, (4, 2)."""
        poses = self._poses_port.Eval(context)
        twists = self._velocities_port.Eval(context)
        out = np.empty((NUM_FEET, 2))
        for i, b in enumerate(self._indices.shank_body_indices):
            r = poses[int(b)].rotation().multiply(self._foot_centers[i])  # shank origin -> foot centre, world
            out[i] = (twists[int(b)].translational() + np.cross(twists[int(b)].rotational(), r))[:2]
        return out

    def _reward_inputs(self, context) -> RewardInputs:
        x = self._state_port.Eval(context)
        R_WB = quaternion_to_rotation(x[0:4])
        past = self._past(context)
        contact = self._foot_contact(context)
        in_contact = contact > 0.5
        swing = swing_bookkeeping(in_contact, past["contact_prev"] > 0.5, past["swing_time"], self._dt,
                                  self._weights.air_time_min_swing, past["swing_apex"])
        foot_h, foot_v = self._foot_height_cache.Eval(context), self._foot_velocities(context)
        base_xy = x[4:6].reshape(1, 2)
        one = lambda a: np.asarray(a, float)[None]
        return RewardInputs.trusted(
            command=one(self._command_port.Eval(context)),
            base_lin_vel=one(R_WB.T @ x[22:25]),
            base_ang_vel=one(R_WB.T @ x[19:22]),
            gravity_base=one(R_WB.T @ np.array([0.0, 0.0, 1.0])),
            base_height=np.array([x[6] - float(self._terrain.height(base_xy)[0])]),
            nominal_height=np.array([self._nominal_height]),
            q=one(x[7:19]), q_nominal=one(self._nominal_q), qd=one(x[25:37]), qd_prev=one(past["qd_prev"]),
            tau=one(self._torque_port.Eval(context)),
            q_des=one(self._q_des_port.Eval(context)), q_des_prev=one(past["q_des_prev"]),
            q_des_prev2=one(past["q_des_prev2"]),
            foot_contact=one(in_contact), foot_velocity_xy=one(foot_v),
            swing_time=one(swing["swing_time"]), last_swing_duration=one(swing["last_swing_duration"]),
            first_contact=one(swing["first_contact"]), foot_height=one(foot_h),
            last_swing_apex=one(swing["last_swing_apex"]), dt=self._dt)

    # --- callbacks ----------------------------------------------------------------------------
    def CalcRewardTerms(self, context, output: BasicVector) -> None:
        terms = compute_rewards(self._reward_inputs(context), self._weights)
        output.SetFromVector(np.array([terms[name][0] for name in REWARD_TERMS]))

    def CalcTermination(self, context, output: BasicVector) -> None:
        output.SetAtIndex(0, self._contacts_cache.Eval(context)[NUM_FEET])

    def CalcFootContact(self, context, output: BasicVector) -> None:
        output.SetFromVector(self._foot_contact(context))

    def DoStorePast(self, context, discrete_state) -> None:
        x = self._state_port.Eval(context)
        past = self._past(context)
        contact = self._foot_contact(context)
        # The swing clock at this tick, as the outputs computed it for the step that just ended.
        swing = np.where(contact > 0.5, 0.0, past["swing_time"] + self._dt)
        apex = swing_apex_at_tick(contact > 0.5, past["swing_apex"], self._foot_height_cache.Eval(context))
        if context.get_discrete_state(self._primed).GetAtIndex(0) == 0:
            swing = apex = np.zeros(NUM_FEET)
        discrete_state.get_mutable_vector(self._qd_prev).SetFromVector(x[25:37])
        discrete_state.get_mutable_vector(self._q_des_prev2).SetFromVector(past["q_des_prev"])
        discrete_state.get_mutable_vector(self._q_des_prev).SetFromVector(self._q_des_port.Eval(context))
        discrete_state.get_mutable_vector(self._contact_prev).SetFromVector(contact)
        discrete_state.get_mutable_vector(self._swing_time).SetFromVector(swing)
        discrete_state.get_mutable_vector(self._swing_apex).SetFromVector(apex)
        discrete_state.get_mutable_vector(self._primed).SetAtIndex(0, 1.0)
