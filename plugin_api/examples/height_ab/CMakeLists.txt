# An out-of-tree gnclab estimator in C++ with Eigen: needs only the installed package.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<gnclab install prefix> && cmake --build build
# then drop build/example_height_ab.so, its manifest and its firmware archives
# (example_height_ab.*) into any folder on GNC_PLUGIN_PATH.
cmake_minimum_required(VERSION 3.25)
project(example_height_ab LANGUAGES CXX)
find_package(gnclab 0.2 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
gnc_add_plugin(example_height_ab SOURCES height_ab.cpp)
target_link_libraries(example_height_ab PRIVATE Eigen3::Eigen)
