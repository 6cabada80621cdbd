# Plant -> everyone: run phase and clock.
# Wire type fdir_msgs::msg::dds_::RunStatus_ (fdir-team --naming ros2); field for field idl/fdir_msgs.idl fdir_msgs::RunStatus.
int32 state
int64 step
int64 steps_total
float64 t
uint64 lost_mask
int64 deadline_misses
float64 wall_seconds
uint64 stalled_mask  # bit j: vehicle j silent for kStallAfterSeconds (1 s) or more, not yet lost
uint64 run_id  # the sender's run (RunIdentity, chosen at launch; 0: none)
