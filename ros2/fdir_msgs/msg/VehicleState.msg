# Agent i -> its listeners: shared state at step k (leader also carries u0).
# Wire type fdir_msgs::msg::dds_::VehicleState_ (fdir-team --naming ros2); field for field idl/fdir_msgs.idl fdir_msgs::VehicleState.
int32 vehicle
int64 step
float64 t
int32 n
float64[12] x
int32 m
float64[6] u0
int32 fdir_reports
uint64 run_id  # the sender's run (RunIdentity, chosen at launch; 0: none)
