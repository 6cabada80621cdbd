# Operator -> switcher: change the graph.
# Wire type fdir_msgs::msg::dds_::GraphSwitchCommand_ (fdir-team --naming ros2); field for field idl/fdir_msgs.idl fdir_msgs::GraphSwitchCommand.
int64 request_id
uint8[32] graph  # text, NUL-terminated (char[] in the IDL)
int32 apply_now
float64 t_apply
uint64 run_id  # the sender's run (RunIdentity, chosen at launch; 0: none)
