# Plant -> everyone: the answer to one FaultCommand.
# Wire type fdir_msgs::msg::dds_::FaultAck_ (fdir-team --naming ros2); field for field idl/fdir_msgs.idl fdir_msgs::FaultAck.
int64 request_id
int32 accepted
float64 t_apply
uint8[160] reason  # NUL-terminated (char[] in the IDL)
uint64 run_id  # the sender's run (RunIdentity, chosen at launch; 0: none)
