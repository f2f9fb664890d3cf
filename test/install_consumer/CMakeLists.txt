# An outside project built against an installed fisheyetri (scripts/quickstart.sh test):
#   cmake -S test/install_consumer -B build/consumer -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build/consumer
#   build/consumer/consumer     (exit status 0 when the point is certified and where it belongs)
cmake_minimum_required(VERSION 3.18)
project(fisheyetri_install_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(fisheyetri 0.1 CONFIG REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE fisheyetri::fisheyetri)
