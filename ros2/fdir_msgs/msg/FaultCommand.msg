# Operator or scenario -> plant: make an actuator misbehave from t_apply.
# Wire type fdir_msgs::msg::dds_::FaultCommand_ (fdir-team --naming ros2); field for field idl/fdir_msgs.idl fdir_msgs::FaultCommand.
int64 request_id
int32 vehicle
int32 actuator
int32 type
float64 effectiveness
int32 has_value
float64 value
int32 apply_now
float64 t_apply
uint64 run_id  # the sender's run (RunIdentity, chosen at launch; 0: none)
