# `cmake --install`: the libraries, their headers (include/softimpact/{dem,coupling,studies,fem}) and
# SoftImpactConfig.cmake, so that another project can find_package(SoftImpact), implement its
# own coupling::Target and run an impact (tests/consumer does).
include(CMakePackageConfigHelpers)
set(_softimpact_targets softimpact_dem softimpact_coupling softimpact_coupling_plate
    softimpact_scene softimpact_studies)
set_target_properties(softimpact_dem PROPERTIES EXPORT_NAME dem)
set_target_properties(softimpact_coupling PROPERTIES EXPORT_NAME coupling)
set_target_properties(softimpact_coupling_plate PROPERTIES EXPORT_NAME coupling_plate)
set_target_properties(softimpact_scene PROPERTIES EXPORT_NAME scene)
set_target_properties(softimpact_studies PROPERTIES EXPORT_NAME studies)
if(TARGET softimpact_fem)
  set_target_properties(softimpact_fem PROPERTIES EXPORT_NAME fem)
  list(APPEND _softimpact_targets softimpact_fem)
  # fem's public headers: those that include no deal.II.
  install(FILES fem/failure_criteria.h fem/laminate.h fem/library_messages.h fem/mesh_steps.h
                fem/plate_command.h
                fem/plate_model.h
                fem/plate_parameters.h fem/ply_damage.h fem/ranks.h
          DESTINATION include/softimpact/fem)
else()
  set(SOFTIMPACT_WITH_FEM OFF)
endif()
install(TARGETS ${_softimpact_targets} EXPORT SoftImpactTargets ARCHIVE DESTINATION lib
        INCLUDES DESTINATION include/softimpact)
install(DIRECTORY dem coupling studies DESTINATION include/softimpact FILES_MATCHING PATTERN "*.h")
install(EXPORT SoftImpactTargets NAMESPACE SoftImpact:: DESTINATION lib/cmake/SoftImpact)
configure_package_config_file(cmake/SoftImpactConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/SoftImpactConfig.cmake
                              INSTALL_DESTINATION lib/cmake/SoftImpact)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/SoftImpactConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/SoftImpactConfig.cmake
              ${CMAKE_BINARY_DIR}/SoftImpactConfigVersion.cmake
        DESTINATION lib/cmake/SoftImpact)
# The command-line program, with the plot scripts and the default coupled scene beside it
# (share/softimpact: it looks for them next to its own folder).
install(TARGETS softimpact RUNTIME DESTINATION bin)
install(DIRECTORY ${CMAKE_BINARY_DIR}/share/softimpact DESTINATION share)
