# Planning group of default_arm.urdf (format: docs/cspace.md).
name: arm
group: [joint1, joint2, joint3]
allowed_collisions: []
