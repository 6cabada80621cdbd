# Agent or monitor -> plant: start-up handshake.
# Wire type fdir_msgs::msg::dds_::ParticipantStatus_ (fdir-team --naming ros2); field for field idl/fdir_msgs.idl fdir_msgs::ParticipantStatus.
int32 vehicle
int32 state
float64 certificate
uint8[160] reason  # kFailed: why the process could not start, NUL-terminated (char[] in the IDL)
int32 graph_seq  # kMatched: the pending neighbour set whose in-neighbours are matched; kRejoined: the step it resumes at
uint64 run_id  # the sender's run (RunIdentity, chosen at launch; 0: none)
