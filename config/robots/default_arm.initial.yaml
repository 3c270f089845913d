# State the demo's joint-state player holds at start for default_arm.urdf
# (launch/demo.launch): the start of the demo's feasible query, free in the
# default scene (all zeros would put link1 through east_wall).
joint1: 0.5
joint2: -1.1
joint3: 0.2
