# The libFuzzer target for the --config TOML reader, built with clang (the main
# build's compiler need not be): the top-level build adds it as an external
# project when clang++ with libFuzzer is installed, and ctest runs it briefly.
#   fuzz_config [-max_total_time=S] CORPUS_DIR
cmake_minimum_required(VERSION 3.18)
project(groove_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
set(R ${GROOVE_ROOT})
add_executable(fuzz_config fuzz_config.cpp ${R}/app/params.cpp ${R}/app/common.cpp
               ${R}/core/src/design.cpp ${R}/core/src/parameter.cpp ${R}/core/src/physics.cpp)
target_include_directories(fuzz_config PRIVATE ${R}/app ${R}/core/include ${R}/geometry/include
                           ${R}/runfile/include ${R}/solver/include)
target_compile_options(fuzz_config PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
                       -fno-sanitize-recover=undefined)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_config PRIVATE Eigen3::Eigen CLI11::CLI11 tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json)
