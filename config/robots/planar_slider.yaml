name: slider
group: [x, y]
