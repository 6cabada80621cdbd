# Plant -> monitor: ground truth.
# Wire type fdir_msgs::msg::dds_::PlantTruth_ (fdir-team --naming ros2); field for field idl/fdir_msgs.idl fdir_msgs::PlantTruth.
int32 vehicle
int64 step
float64 t
int32 n
float64[12] x
int32 m
float64[6] u_commanded
float64[6] u_applied
int64 command_step  # the step whose command u_commanded is (< step: late, held)
uint64 run_id  # the sender's run (RunIdentity, chosen at launch; 0: none)
