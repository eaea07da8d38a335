# A short behavior cloning run for the README's main job: the paper preset's model and
# optimizer with a higher learning rate, so that a couple of minutes already show learning.
model:
  stem_channels: 16
  stream_channels: 24
  hidden: 128
optimizer:
  learning_rate: 1.0e-3
  rmsprop_alpha: 0.99
  decay_every_epochs: 5
  decay_factor: 0.7
loss:
  action_weight: 1.0
  social_force_weight: 1.0
epochs: 10
batch_size: 64
seed: 1
threads: 2
chunk_size: 32
checkpoint_every_epochs: 5
shuffle_buffer: 16384
