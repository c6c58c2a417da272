"""travnav on ROS 2: the live node (``travnav ros``), the simulator bridge (``travnav
sim-ros``) and the local build of the interface packages the PyPI wheels lack.

Only :mod:`travnav.ros.node`, :mod:`travnav.ros.sim_bridge` and the player import rclpy;
:mod:`travnav.ros.core`, :mod:`travnav.ros.params` and :mod:`travnav.ros.interfaces` work
without it. See docs/ros.md.
"""
