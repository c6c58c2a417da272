"""travnav.sim: the paper's scenarios in pybullet (camera + 2D LiDAR), their SLAM-style static
maps, and the closed navigation loop (Algorithm 1) that compares the baseline costmap with the
action-aware one. Scenario schema: docs/scenarios.md.

Entry points: :func:`travnav.sim.scenario.load_scenario`, :class:`travnav.sim.world.SimWorld`,
:func:`travnav.sim.loop.run_scenario` and :func:`travnav.sim.loop.run_both`.
"""

from travnav.sim.scenario import Scenario, list_scenarios, load_scenario, scenario_path

__all__ = ["Scenario", "list_scenarios", "load_scenario", "scenario_path"]
