# socnav's GAIL recipe (gail_socnav.yaml) sampling the six scenarios and three of the four
# real crowds (reactive: crowd_eth, crowd_hotel, crowd_univ), leaving ZARA1 out for the
# test; everything else as gail_socnav.yaml.
base: gail_socnav.yaml
world:
  scenarios: [passing, overtaking, crossing, group_passing_out, group_passing_between, group_crossing, crowd_eth, crowd_hotel, crowd_univ]
