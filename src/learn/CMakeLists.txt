socnav_module(learn
  SOURCES batch_stream.cpp behavior_cloning.cpp checkpoint.cpp chunk_ranks.cpp chunked_gradient.cpp generator.cpp model_info.cpp
          critic.cpp score_network.cpp torchscript.cpp trpo.cpp
  DEPENDS socnav::core socnav::dist ${TORCH_LIBRARIES}
  PRIVATE_DEPENDS socnav::data)
# LibTorch's headers are not warning-free under -Wextra
target_include_directories(socnav_learn SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
socnav_unity_group(socnav_learn training batch_stream.cpp behavior_cloning.cpp checkpoint.cpp chunk_ranks.cpp
                   chunked_gradient.cpp)
socnav_unity_group(socnav_learn networks generator.cpp model_info.cpp critic.cpp score_network.cpp trpo.cpp)
