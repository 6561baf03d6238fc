# A consumer of the installed package: find_package(strapdown) and link.
cmake_minimum_required(VERSION 3.16)
project(strapdown_example LANGUAGES CXX)

find_package(strapdown 0.1 REQUIRED)

add_executable(memo_budget memo_budget.cpp)
target_link_libraries(memo_budget PRIVATE strapdown::strapdown)

add_executable(own_trajectory own_trajectory.cpp)
target_link_libraries(own_trajectory PRIVATE strapdown::strapdown)
