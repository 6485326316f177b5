# The DEM core: plain C++, no deal.II, so it builds in seconds and can be reused alone.
add_library(softimpact_dem STATIC
  particles.cc contact_search.cc pair_forces.cc joint_forces.cc wall_forces.cc system.cc thread_team.cc stability.cc
  impactor_builder.cc io.cc system_state.cc cube_file.cc cube_cache.cc checked_file.cc digest.cc)
target_include_directories(softimpact_dem PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                                                 $<INSTALL_INTERFACE:include/softimpact>)
target_compile_options(softimpact_dem PRIVATE ${SOFTIMPACT_WARNINGS})
# The force loops compute every candidate pair and select results without branches; the
# compiler vectorises such selections only when floating-point operations may not trap.
# Neither flag changes a result (no trap handler is ever installed; errno is never read).
# No contraction into fused multiply-adds: the AVX2 and baseline versions of the vectorised
# loops (chosen at run time) then give the same bits, as does any -march.
target_compile_options(softimpact_dem PRIVATE -fno-math-errno -fno-trapping-math
                                              -ffp-contract=off -fopenmp-simd)
if(OpenMP_CXX_FOUND)
  target_link_libraries(softimpact_dem PUBLIC OpenMP::OpenMP_CXX)
endif()
