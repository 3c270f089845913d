# Planning group of planar_3r_elbows.urdf (format: docs/cspace.md).
name: arm
group: [joint1, joint2, joint3]
