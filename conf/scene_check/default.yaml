# Build the task scene and hold the home pose under joint PD (conf/robot stand_gains).
episodes: 3
duration_s: 3.0
min_pelvis_height: 0.6
max_tilt_deg: 15.0
