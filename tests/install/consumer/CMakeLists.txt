# A project outside fdir-team that uses its installed design library (tests/install/test_install.py).
cmake_minimum_required(VERSION 3.22)
project(fdir_consumer LANGUAGES CXX)
find_package(fdir_team 0.9 REQUIRED)
add_executable(fdir_consumer main.cc)
target_link_libraries(fdir_consumer PRIVATE fdir_team::supervisor_free)
