std_msgs/Header header   # stamp: when taken; frame_id: the robot's frame
vantage_interfaces/Bearing[] bearings
