# Plant -> everyone: a fault the plant has just applied (its ground-truth log).
# Wire type fdir_msgs::msg::dds_::FaultApplied_ (fdir-team --naming ros2); field for field idl/fdir_msgs.idl fdir_msgs::FaultApplied.
int64 step
float64 t
int32 vehicle
int32 actuator
int32 type
float64 effectiveness
float64 stuck_value
int64 request_id
int32 scenario_index
uint64 run_id  # the sender's run (RunIdentity, chosen at launch; 0: none)
