# An out-of-tree vgrasp plugin: build it against an installed vgrasp SDK.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/vgrasp/install
#   cmake --build build
#   vgrasp plugins --plugin-path build
cmake_minimum_required(VERSION 3.16)
project(hello_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(vgrasp REQUIRED)
vgrasp_add_plugin(hello_plugin SOURCES brightest_pixel.cpp)
