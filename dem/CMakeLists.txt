# The DEM core: plain C++, no deal.II, so it builds in seconds and can be reused alone.
add_library(softimpact_dem STATIC
  particles.cc contact_search.cc forces.cc system.cc stability.cc impactor_builder.cc io.cc)
target_include_directories(softimpact_dem PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(softimpact_dem PRIVATE ${SOFTIMPACT_WARNINGS})
if(OpenMP_CXX_FOUND)
  target_link_libraries(softimpact_dem PUBLIC OpenMP::OpenMP_CXX)
endif()
