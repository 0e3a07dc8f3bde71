"""Moving obstacles: closed-form paths, crowds, and the plan the loops ask (docs/dynamic.md).

* :mod:`fuzzynav.motion.paths`: a circle's centre at time ``t`` for constant velocity and
  for waypoint loops (exact, closed form);
* :mod:`fuzzynav.motion.orca`: optimal reciprocal collision avoidance (van den Berg et al.
  2011), vectorised across agents and episodes;
* :mod:`fuzzynav.motion.social`: the social-force model (Helbing & Molnar 1995), vectorised
  the same way;
* :mod:`fuzzynav.motion.crowd`: a seeded crowd of agents shuttling between two points,
  rolled out with ORCA or the social-force model (or stepped with the robot, reactive);
* :mod:`fuzzynav.motion.plan`: :class:`MotionPlan`, every obstacle centre of ``n``
  episodes at their times, which :func:`fuzzynav.simulate` and
  :func:`fuzzynav.sim.simulate_batch` ask each step when a scenario is dynamic.

numpy only; imports nothing above :mod:`fuzzynav.scenarios`.
"""

from fuzzynav.motion.paths import loop_position, waypoint_loop
from fuzzynav.motion.plan import MotionPlan, snapshot

__all__ = ["MotionPlan", "loop_position", "snapshot", "waypoint_loop"]
