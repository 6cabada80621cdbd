# Agent i -> monitor: what the controller computed at step k.
# Wire type fdir_msgs::msg::dds_::Telemetry_ (fdir-team --naming ros2); field for field idl/fdir_msgs.idl fdir_msgs::Telemetry.
int32 vehicle
int64 step
float64 t
int32 n
float64[12] e
int32 m
float64[6] u
float64[6] u_feedback
float64 probe_energy  # the FDI's dither added to the commands so far: sum |d|^2 dt
float64 probe_time  # s with a dither on some channel
float64 probe_peak  # largest |d| entry
int32 probes  # dither onsets (a channel's dither going from off to on)
uint64 run_id  # the sender's run (RunIdentity, chosen at launch; 0: none)
