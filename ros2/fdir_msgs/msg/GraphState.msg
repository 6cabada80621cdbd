# Switcher -> plant and monitor: the graph in force from step_from on.
# Wire type fdir_msgs::msg::dds_::GraphState_ (fdir-team --naming ros2); field for field idl/fdir_msgs.idl fdir_msgs::GraphState.
int32 seq
int32 graph_index
uint8[32] name  # text, NUL-terminated (char[] in the IDL)
int64 step_from
float64 t_switch
int32 directed
int32 edge_count
int32[128] edge_from
int32[128] edge_to
uint64 run_id  # the sender's run (RunIdentity, chosen at launch; 0: none)
