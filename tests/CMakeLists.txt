include(GoogleTest)

# Each test's limit; `make sanitize` raises it, since AddressSanitizer runs the pipeline
# tests about ten times slower.
set(SOCNAV_TEST_TIMEOUT_S 300 CACHE STRING "seconds each test may take")

# socnav_test(NAME SOURCES ... LIBS ...): one GoogleTest program per module folder.
function(socnav_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main socnav_warnings)
  # shared test helpers (error_of.h)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    SOCNAV_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
    SOCNAV_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs"
    SOCNAV_BINARY="$<TARGET_FILE:socnav>")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT ${SOCNAV_TEST_TIMEOUT_S})
endfunction()

socnav_test(core_test SOURCES core/config_test.cpp core/geometry_test.cpp core/io_test.cpp core/rng_test.cpp
            LIBS socnav::core)
socnav_test(sim_test SOURCES sim/social_force_test.cpp sim/world_test.cpp sim/pedestrian_test.cpp sim/obstacle_test.cpp
                             sim/scenario_test.cpp sim/recording_test.cpp sim/recorded_crowd_test.cpp
                             sim/body_contact_test.cpp
            LIBS socnav::sim socnav::expert nlohmann_json::nlohmann_json Threads::Threads)
# the recordings of data/eth_ucy, which the recording test reads
target_compile_definitions(sim_test PRIVATE SOCNAV_ETH_UCY_DIR="${PROJECT_SOURCE_DIR}/data/eth_ucy")
socnav_test(sensors_test SOURCES sensors/camera_test.cpp sensors/scene_test.cpp
            LIBS socnav::sensors opencv_imgcodecs opencv_core)
target_include_directories(sensors_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
socnav_test(expert_test SOURCES expert/labels_test.cpp LIBS socnav::expert)
socnav_test(crowds_test SOURCES crowds/calibration_test.cpp crowds/free_run_test.cpp crowds/prediction_test.cpp
                               crowds/sim_preset_test.cpp crowds/statistics_test.cpp
            LIBS socnav::crowds)
socnav_test(collect_test SOURCES collect/collector_test.cpp LIBS socnav::collect socnav::data)
socnav_test(learn_test SOURCES learn/generator_test.cpp learn/behavior_cloning_test.cpp learn/checkpoint_test.cpp
                             learn/chunked_gradient_test.cpp learn/critic_test.cpp learn/trpo_test.cpp
            LIBS socnav::learn socnav::data)
socnav_unity_group(learn_test models learn/generator_test.cpp learn/checkpoint_test.cpp learn/critic_test.cpp)
socnav_unity_group(learn_test training learn/behavior_cloning_test.cpp learn/chunked_gradient_test.cpp learn/trpo_test.cpp)
socnav_test(app_test SOURCES app/cli_test.cpp app/collect_cli_test.cpp app/pipeline_test.cpp app/trajectory_test.cpp
                            app/scenarios_cli_test.cpp app/train_cli_test.cpp app/evaluate_cli_test.cpp
                            app/pipeline_stages_test.cpp app/export_cli_test.cpp app/platform_cli_test.cpp
                            app/full_disk_resume_test.cpp
            LIBS socnav::eval socnav::expert socnav::data socnav::deploy socnav::learn socnav_front_end
                 nlohmann_json::nlohmann_json)
target_compile_definitions(app_test PRIVATE SOCNAV_LEARN_BINARY="$<TARGET_FILE:socnav-learn>"
                                            SOCNAV_EXPECTED_VERSION="${PROJECT_VERSION}")
add_dependencies(app_test socnav socnav-learn)
# socnav crowds through the binary, apart from app_test, whose own sources compile against LibTorch;
# sim to load the presets it writes
socnav_test(crowds_cli_test SOURCES app/crowds_cli_test.cpp LIBS socnav::sim)
target_compile_definitions(crowds_cli_test PRIVATE SOCNAV_ETH_UCY_DIR="${PROJECT_SOURCE_DIR}/data/eth_ucy")
add_dependencies(crowds_cli_test socnav)
socnav_test(data_test SOURCES data/dataset_test.cpp LIBS socnav::data socnav::data_hdf5_for_tests)
socnav_test(rollout_test SOURCES rollout/rollout_test.cpp rollout/orca_test.cpp
            LIBS socnav::rollout socnav::collect socnav::data socnav::expert)
socnav_test(eval_test SOURCES eval/metrics_test.cpp eval/free_path_test.cpp eval/statistics_test.cpp eval/report_test.cpp
                             eval/crowd_effect_test.cpp eval/figures_test.cpp eval/paired_test.cpp
            LIBS socnav::eval nlohmann_json::nlohmann_json PkgConfig::CAIRO)
socnav_test(view_test SOURCES view/view_test.cpp
            LIBS socnav::view socnav::rollout socnav::eval socnav::sim nlohmann_json::nlohmann_json PkgConfig::HTTPLIB)
target_compile_definitions(view_test PRIVATE SOCNAV_BROWSER_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}/browser"
                                             SOCNAV_SCREENSHOT_DIR="${CMAKE_CURRENT_BINARY_DIR}/view_screenshots")
add_dependencies(view_test socnav socnav-learn)
socnav_test(gail_test SOURCES gail/gail_test.cpp gail/seed_sets_test.cpp
            LIBS socnav::gail socnav::rollout socnav::collect socnav::learn socnav::data)
socnav_test(deploy_test SOURCES deploy/depth_preprocessor_test.cpp deploy/navigator_test.cpp deploy/policy_file_test.cpp
            LIBS socnav::deploy socnav::learn socnav::sensors Threads::Threads)
# seeded mutants of every file kind, through the loaders the commands use
socnav_test(robustness_test SOURCES robustness/mutation_test.cpp
            LIBS socnav::deploy socnav::gail socnav::collect socnav::learn socnav::data socnav::sim socnav::sensors
                 socnav::eval)
# over real ROS 1: built when roscpp and rosmaster are installed, skipped (with the reason) otherwise
find_program(SOCNAV_ROSMASTER rosmaster)
if(ROSCPP_FOUND AND SOCNAV_ROSMASTER)
  socnav_test(ros_test SOURCES ros/ros_integration_test.cpp ros/scene_markers_test.cpp
              LIBS socnav::deploy socnav::learn ros_scene_markers PkgConfig::ROSCPP)
  # a test seed of passing that a robot driving straight at its goal gets through
  target_compile_definitions(ros_test PRIVATE SOCNAV_ROS_SIM="$<TARGET_FILE:ros_sim>"
                                              SOCNAV_ROS_NAVIGATOR="$<TARGET_FILE:ros_navigator>"
                                              SOCNAV_ROS_TEST_SEED="1008")
  add_dependencies(ros_test ros_sim ros_navigator)
else()
  add_test(NAME Ros.SkippedWithoutRos
           COMMAND sh -c "echo 'skipped: ROS 1 is not installed (libroscpp-dev, python3-rosmaster: scripts/bootstrap installs them) or SOCNAV_BUILD_ROS is OFF'; exit 77")
  set_tests_properties(Ros.SkippedWithoutRos PROPERTIES SKIP_RETURN_CODE 77)
endif()
# the Python module's tests (python/tests, pytest), against the module just built
if(SOCNAV_PYTHON_MODULE)
  add_test(NAME Python.pytest COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(Python.pytest PROPERTIES TIMEOUT ${SOCNAV_TEST_TIMEOUT_S}
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SOCNAV_BINARY=$<TARGET_FILE:socnav>")
else()
  add_test(NAME Python.SkippedWithoutPybind11
           COMMAND sh -c "echo 'skipped: pybind11 or numpy is not installed (pybind11-dev, python3-numpy: scripts/bootstrap installs them) or SOCNAV_BUILD_PYTHON is OFF'; exit 77")
  set_tests_properties(Python.SkippedWithoutPybind11 PROPERTIES SKIP_RETURN_CODE 77)
endif()

# under `make sanitize` the MPI tests look for memory errors but not leaks: OpenMPI leaves
# about 120 kB at MPI_Finalize in components it has already unloaded (open-mpi/ompi#12584),
# which LeakSanitizer cannot name and so no suppression can match
set(SOCNAV_MPI_SANITIZER_ENV ASAN_OPTIONS=detect_leaks=0:abort_on_error=1)
# across MPI ranks: 2 ranks on this machine (loopback), when CMake found OpenMPI and mpiexec
if(SOCNAV_MPI AND MPIEXEC_EXECUTABLE)
  add_executable(ranks_test mpi/ranks_test.cpp)
  target_link_libraries(ranks_test PRIVATE socnav::dist socnav::gail socnav::learn socnav::rollout socnav::collect
                                           socnav::data GTest::gtest socnav_warnings)
  target_compile_definitions(ranks_test PRIVATE SOCNAV_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")
  target_include_directories(ranks_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # as root (containers, CI) OpenMPI wants both of these; 2 ranks may exceed the cores
  set(SOCNAV_MPI_TEST_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
                          ${SOCNAV_MPI_SANITIZER_ENV})
  add_test(NAME Mpi.TwoRanksEqualOneProcess
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe $<TARGET_FILE:ranks_test>)
  add_test(NAME Mpi.EvaluateOnTwoRanksWritesTheSameFiles
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi/evaluate_ranks_test.sh $<TARGET_FILE:socnav> ${MPIEXEC_EXECUTABLE}
                   ${CMAKE_CURRENT_BINARY_DIR}/evaluate_ranks)
  set_tests_properties(Mpi.TwoRanksEqualOneProcess Mpi.EvaluateOnTwoRanksWritesTheSameFiles
                       PROPERTIES TIMEOUT ${SOCNAV_TEST_TIMEOUT_S} ENVIRONMENT "${SOCNAV_MPI_TEST_ENV}")
else()
  add_test(NAME Mpi.SkippedWithoutMpi
           COMMAND sh -c "echo 'skipped: OpenMPI is not installed (libopenmpi-dev, openmpi-bin: scripts/bootstrap installs them) or SOCNAV_BUILD_MPI is OFF'; exit 77")
  set_tests_properties(Mpi.SkippedWithoutMpi PROPERTIES SKIP_RETURN_CODE 77)
endif()

# `socnav collect` across MPI ranks writes what one process writes (tests/collect/mpi_collect_test.py);
# h5py compares the files: Debian's python3-h5py is /usr/bin/python3's, which need not be the python3 first on PATH
set(SOCNAV_H5PY_PYTHON "")
foreach(python ${Python3_EXECUTABLE} /usr/bin/python3)
  if(NOT SOCNAV_H5PY_PYTHON AND EXISTS ${python})
    execute_process(COMMAND ${python} -c "import h5py" RESULT_VARIABLE no_h5py OUTPUT_QUIET ERROR_QUIET)
    if(no_h5py EQUAL 0)
      set(SOCNAV_H5PY_PYTHON ${python})
    endif()
  endif()
endforeach()
if(SOCNAV_MPI AND MPIEXEC_EXECUTABLE AND SOCNAV_H5PY_PYTHON)
  add_test(NAME Collect.MpiRanksWriteWhatOneProcessWrites
           COMMAND ${SOCNAV_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/collect/mpi_collect_test.py $<TARGET_FILE:socnav>
                   ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/collect/mpi_collect.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/mpi_collect_test)
  set_tests_properties(Collect.MpiRanksWriteWhatOneProcessWrites PROPERTIES TIMEOUT ${SOCNAV_TEST_TIMEOUT_S}
                       ENVIRONMENT "${SOCNAV_MPI_SANITIZER_ENV}")
else()
  add_test(NAME Collect.MpiSkippedWithoutMpiOrH5py
           COMMAND sh -c "echo 'skipped: OpenMPI (libopenmpi-dev, openmpi-bin) or python3-h5py is not installed, or SOCNAV_BUILD_MPI is OFF'; exit 77")
  set_tests_properties(Collect.MpiSkippedWithoutMpiOrH5py PROPERTIES SKIP_RETURN_CODE 77)
endif()

# every relative link in README.md and docs/ resolves, anchors included (scripts/check_links.py);
# the top level looks for Python only when the Python module is wanted, so look here too
if(NOT Python3_Interpreter_FOUND)
  find_package(Python3 COMPONENTS Interpreter)
endif()
if(Python3_Interpreter_FOUND)
  add_test(NAME Docs.RelativeLinksResolve
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_links.py ${PROJECT_SOURCE_DIR})
endif()
