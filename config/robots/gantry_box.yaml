name: gantry
group: [x, y, z]
