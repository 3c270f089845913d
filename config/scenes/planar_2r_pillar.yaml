# Scene for config/robots/planar_2r.urdf: one upright pillar in reach of
# link 2 only (link 1 ends at 0.54 m; the pillar's nearest face is 0.68 m
# from the base). Link 2 folds past it: free configuration space is one
# component (a thin C-obstacle band in the joint1/joint2 square).
frame: world
objects:
  - id: pillar
    type: box
    dimensions: [0.15, 0.15, 0.3]
    position: [0.75, 0.3, 0.15]
