# dspile-closure: the closure tool (residual against measured data -> missing effect; doc/closure.md). C++17, Eigen
# and nlohmann::json (Debian nlohmann-json3-dev) for the JSON reports; runs the model through lmp.
# Added to the top-level build by `add_subdirectory(closure)`; also builds standalone:
#   cmake -S closure -B build-closure && cmake --build build-closure -j2
cmake_minimum_required(VERSION 3.18)
if(NOT DEFINED PROJECT_NAME)
  project(dspile_closure LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
endif()
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(dspile-closure
  src/main.cpp src/csv_table.cpp src/setup_config.cpp src/content_hash.cpp src/model_runner.cpp
  src/measured_data.cpp src/comparison.cpp src/closure_analysis.cpp src/report.cpp src/shown_path.cpp src/synthetic_data.cpp)
target_link_libraries(dspile-closure PRIVATE dspile_common Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(dspile-closure PRIVATE -Wall -Wextra)
