name: body
group: [free]
workspace:
  min: [-1.5, -1.5, 0.0]
  max: [1.5, 1.5, 1.5]
