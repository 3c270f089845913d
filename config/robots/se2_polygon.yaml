name: base
group: [base]
workspace:
  min: [-2.0, -2.0, 0.0]
  max: [2.0, 2.0, 0.0]
