# Behavior cloning, paper preset (Sec. IV): RMSprop, learning rate 1e-4 multiplied by 0.9
# every 20 epochs, 200 epochs, action and social-force losses weighted as below.
model:
  # 123,726 parameters, 9.0 MFLOPs per decision at 80 x 50 (socnav model info)
  stem_channels: 16
  stream_channels: 24
  hidden: 128
optimizer:
  learning_rate: 1.0e-4
  # LibTorch's RMSprop default (Keras, which the paper's code used, has 0.9)
  rmsprop_alpha: 0.99
  decay_every_epochs: 20
  decay_factor: 0.9
loss:
  # the paper compares several ratios of the two tasks: change one of these
  action_weight: 1.0
  social_force_weight: 1.0
epochs: 200
batch_size: 64
seed: 1
# worker threads sharing each batch (LibTorch itself runs on one); any count gives the
# same result, so a run may be resumed with another
threads: 2
# samples per unit of work of a worker; part of the result (changes the rounding)
chunk_size: 32
checkpoint_every_epochs: 20
# pairs shuffled together; the paper's 8,000 training pairs fit, so they are read once
shuffle_buffer: 16384
