# A user's project: finds the installed hopper package and links one target.
cmake_minimum_required(VERSION 3.18)
project(hopper_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(hopper 0.2 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE hopper::hopper)
