# An out-of-tree gnclab plugin in C99, in a C-only project: needs only the installed package.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<gnclab install prefix> && cmake --build build
# then drop build/example_hover_pd_c.so into any folder on GNC_PLUGIN_PATH.
cmake_minimum_required(VERSION 3.25)
project(example_hover_pd_c LANGUAGES C)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
find_package(gnclab 0.2 REQUIRED)
gnc_add_plugin(example_hover_pd_c C SOURCES hover_pd.c)
