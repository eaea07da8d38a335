# crowd_zara1 with its people replayed along their recorded paths: they ignore the robot,
# and someone may walk into it (a pedestrian-caused collision)
base: crowd_zara1.yaml
name: crowd_zara1_replay
label: "(p)"
description: "Real people on a shopping street in Nicosia (UCY ZARA1 recording), replayed: they follow their recorded paths whatever the robot does."
crowd:
  mode: replay
