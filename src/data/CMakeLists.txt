# HDF5 only here (docs/design.md): linked privately, its headers stay out of include/socnav/data
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(ZLIB REQUIRED)  # the collection journal's checksums and compression

socnav_module(data
  SOURCES dataset_reader.cpp dataset_writer.cpp journal.cpp layout.cpp
  DEPENDS socnav::core
  PRIVATE_DEPENDS hdf5::hdf5_cpp hdf5::hdf5 ZLIB::ZLIB)

# for data_test alone, which makes malformed files with the HDF5 API
add_library(socnav_data_hdf5_for_tests INTERFACE)
add_library(socnav::data_hdf5_for_tests ALIAS socnav_data_hdf5_for_tests)
target_link_libraries(socnav_data_hdf5_for_tests INTERFACE hdf5::hdf5_cpp hdf5::hdf5)
