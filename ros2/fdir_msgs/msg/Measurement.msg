# Plant -> agent i: the vehicle's own measured state at step k.
# Wire type fdir_msgs::msg::dds_::Measurement_ (fdir-team --naming ros2); field for field idl/fdir_msgs.idl fdir_msgs::Measurement.
int32 vehicle
int64 step
float64 t
int32 n
float64[12] x
uint64 lost_mask
int32 faults_applied  # FaultApplied records of this vehicle published up to this step
int32 graph_seq  # communication graphs in force so far (0: the scenario's first)
int64 held_step  # the step whose command the plant held over step k - 1 to k (-1: none yet)
int32 m
float64[6] u_held  # that command
uint64 run_id  # the sender's run (RunIdentity, chosen at launch; 0: none)
