# crowd_hotel with its people replayed along their recorded paths: they ignore the robot,
# and someone may walk into it (a pedestrian-caused collision)
base: crowd_hotel.yaml
name: crowd_hotel_replay
label: "(o)"
description: "Real people on the pavement before a hotel in Zurich (BIWI HOTEL recording), replayed: they follow their recorded paths whatever the robot does."
crowd:
  mode: replay
