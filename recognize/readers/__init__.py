"""What recognition reads: the recording CSV (:mod:`~recognize.readers.recording`),
ROS bags (:mod:`~recognize.readers.rosbag`), the tong geometry
(:mod:`~recognize.readers.tongs`) and the two-pad formula that turns pad
wrenches into grip, friction and the net wrench (:mod:`~recognize.readers.pads`)."""
