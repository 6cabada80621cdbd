# Agent i -> plant: actuator command for step k.
# Wire type fdir_msgs::msg::dds_::Command_ (fdir-team --naming ros2); field for field idl/fdir_msgs.idl fdir_msgs::Command.
int32 vehicle
int64 step
int32 m
float64[6] u
uint64 run_id  # the sender's run (RunIdentity, chosen at launch; 0: none)
