cmake_minimum_required(VERSION 3.20)
project(slosh VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

option(SLOSH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SLOSH_WITH_RENDER "Build the OSMesa renderer" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CHOLMOD REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

add_library(slosh_warnings INTERFACE)
target_compile_options(slosh_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)

add_subdirectory(sim)
if(SLOSH_WITH_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(app)

if(SLOSH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(SLOSH_WITH_RENDER)
  add_subdirectory(bench)
endif()
