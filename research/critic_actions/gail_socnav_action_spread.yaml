# Tuning variant (not a shipped recipe): gail_socnav with the critic reading the executed
# action in its spread over the expert's pairs (research/critic_actions/README.md).
base: ../../configs/train/gail_socnav.yaml
critic:
  action_scaling: expert_spread
