name: arm
group: [joint1, joint2]
