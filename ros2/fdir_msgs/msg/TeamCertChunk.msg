# Agent i -> its communication neighbours: one chunk of one message of the team-certificate protocol.
# Wire type fdir_msgs::msg::dds_::TeamCertChunk_ (fdir-team --naming ros2); field for field idl/fdir_msgs.idl fdir_msgs::TeamCertChunk.
int32 vehicle  # sender
int32 to  # addressee (a link of the sender)
int64 session
int32 kind
int32 phase
int32 step
int64 commit_step
int32 proposer
int64 seq  # the sender's chunk counter
int32 length  # doubles of the whole message
int32 offset  # index of this chunk's first double
int32 count  # doubles in this chunk
float64[64] data
uint64 run_id  # the sender's run (RunIdentity, chosen at launch; 0: none)
