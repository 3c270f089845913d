# No obstacles: the whole configuration space within the joint limits is free.
frame: world
objects: []
