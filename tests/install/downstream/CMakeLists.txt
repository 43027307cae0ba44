# A project outside creepdem that uses its installed package (tests/install/CMakeLists.txt).
cmake_minimum_required(VERSION 3.25)
project(creepdem_downstream LANGUAGES CXX)
find_package(creepdem 0.1 REQUIRED)
add_executable(app main.cpp)
target_link_libraries(app PRIVATE creepdem::dem creepdem::study)
