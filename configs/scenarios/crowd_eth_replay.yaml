# crowd_eth with its people replayed along their recorded paths: they ignore the robot,
# and someone may walk into it (a pedestrian-caused collision)
base: crowd_eth.yaml
name: crowd_eth_replay
label: "(n)"
description: "Real people at the entrance of ETH Zurich (BIWI ETH recording), replayed: they follow their recorded paths whatever the robot does."
crowd:
  mode: replay
