"""travnav.io: ROS data in and out without a ROS installation.

``typestore`` (the message types, vision_msgs included), ``msgs`` (one numpy conversion per
message type), ``tf`` (a tf2-style transform buffer), ``sync`` (ApproximateTime matching),
``bag`` (frames from ROS 1 / ROS 2 bags through rosbags' AnyReader) and ``mcap_sink`` (ROS 2
MCAP out, for Foxglove and rviz2). Everything here is pure Python over rosbags and mcap.
"""
