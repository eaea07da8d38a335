# crowd_univ with its people replayed along their recorded paths: they ignore the robot,
# and someone may walk into it (a pedestrian-caused collision)
base: crowd_univ.yaml
name: crowd_univ_replay
label: "(q)"
description: "A dense crowd of students at the University of Cyprus (UCY students001 recording, up to 75 people at once), replayed: they follow their recorded paths whatever the robot does."
crowd:
  mode: replay
