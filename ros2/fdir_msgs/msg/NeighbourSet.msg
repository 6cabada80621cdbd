# Switcher -> vehicle i: its own in-neighbours in graph seq.
# Wire type fdir_msgs::msg::dds_::NeighbourSet_ (fdir-team --naming ros2); field for field idl/fdir_msgs.idl fdir_msgs::NeighbourSet.
int32 vehicle
int32 seq
int64 step_from
float64 t_switch
int32 pinned
int32 count
int32[64] in_neighbours
uint64 run_id  # the sender's run (RunIdentity, chosen at launch; 0: none)
