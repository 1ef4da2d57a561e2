# A project outside groove's tree that uses the installed package the documented way
# (docs/library.md): find_package(groove), link groove::groove.
cmake_minimum_required(VERSION 3.20)
project(groove_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(groove 0.1 REQUIRED)
message(STATUS "groove ${groove_VERSION} from ${groove_DIR}")
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE groove::groove)
