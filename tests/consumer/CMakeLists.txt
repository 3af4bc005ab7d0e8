# A project outside multinav that uses the installed package (issue 12): CI installs multinav to a
# temporary prefix, builds this against it and runs it (.ci/run).
#   cmake -S tests/consumer -B build-consumer -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-consumer
cmake_minimum_required(VERSION 3.22)
project(multinav_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(multinav 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE multinav::core)
