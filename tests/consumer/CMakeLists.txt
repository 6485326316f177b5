# Another project using the installed SoftImpact: its own target, an impact run against it.
# Built and run by the test suite against a fresh install (run.cmake).
cmake_minimum_required(VERSION 3.16)
project(SoftImpactConsumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(SoftImpact 0.1 REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer SoftImpact::coupling)
# The plate's public headers include no deal.II and are all installed: each compiles from the
# installed tree alone.
if(TARGET SoftImpact::fem)
  add_library(fem_headers OBJECT fem_headers.cc)
  target_link_libraries(fem_headers PRIVATE SoftImpact::coupling)
endif()
