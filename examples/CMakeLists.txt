# A consumer of the installed package: find_package(strapdown) and link.
cmake_minimum_required(VERSION 3.16)
project(strapdown_example LANGUAGES CXX)

find_package(strapdown 0.1 REQUIRED)

add_executable(memo_budget memo_budget.cpp)
target_link_libraries(memo_budget PRIVATE strapdown::strapdown)

add_executable(own_trajectory own_trajectory.cpp)
target_link_libraries(own_trajectory PRIVATE strapdown::strapdown)

# A config to a table through the compiled strapdown::io (installed where
# yaml-cpp and pugixml were found).
if(TARGET strapdown::io)
  add_executable(config_table config_table.cpp)
  target_link_libraries(config_table PRIVATE strapdown::io)
endif()
