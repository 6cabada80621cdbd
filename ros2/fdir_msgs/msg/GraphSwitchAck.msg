# Switcher -> everyone: the answer to one GraphSwitchCommand.
# Wire type fdir_msgs::msg::dds_::GraphSwitchAck_ (fdir-team --naming ros2); field for field idl/fdir_msgs.idl fdir_msgs::GraphSwitchAck.
int64 request_id
int32 accepted
float64 t_apply
int32 seq
uint8[160] reason  # text, NUL-terminated (char[] in the IDL)
uint64 run_id  # the sender's run (RunIdentity, chosen at launch; 0: none)
