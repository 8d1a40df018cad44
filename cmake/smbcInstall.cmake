# Install helpers for the smbc CMake package (see the install section of the top-level
# CMakeLists.txt and cmake/smbcConfig.cmake.in).
#
# Components: smbc_Development (static libraries, headers, CMake package files) and smbc_Runtime
# (the smbc executable, shared libraries when BUILD_SHARED_LIBS is on).

include_guard(GLOBAL)
include(GNUInstallDirs)

set(SMBC_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/smbc" CACHE STRING
    "Where the smbc CMake package files are installed, relative to the prefix")
mark_as_advanced(SMBC_INSTALL_CMAKEDIR)

# smbc_install_library(<target> <export name>): exports <target> as smbc::<export name> in the
# smbcTargets export set and installs it; for a compiled library, also the headers of the calling
# module (MODULE/include/smbc/MODULE/ to include/smbc/MODULE/).
function(smbc_install_library target export_name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  install(TARGETS ${target} EXPORT smbcTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT smbc_Development
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT smbc_Runtime NAMELINK_COMPONENT smbc_Development
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT smbc_Runtime)
  get_target_property(type ${target} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
            COMPONENT smbc_Development FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
  endif()
endfunction()

# smbc_package_dependencies(<out var> TARGETS <target>...): the OpenCV components (core, imgproc,
# ...) that the targets link, PUBLIC or PRIVATE (a static library's PRIVATE dependencies are in
# its exported link interface as $<LINK_ONLY:...>), for find_dependency(OpenCV COMPONENTS ...) in
# smbcConfig.cmake. Warns about a dependency that smbcConfig.cmake.in does not find.
function(smbc_package_dependencies out_var)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "TARGETS")
  set(components)
  foreach(target IN LISTS arg_TARGETS)
    set(deps)
    foreach(property LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
      get_target_property(value ${target} ${property})
      if(value)
        list(APPEND deps ${value})
      endif()
    endforeach()
    foreach(dep IN LISTS deps)
      if(dep MATCHES "BUILD_INTERFACE:")
        continue()  # not exported
      endif()
      # Unwrap $<LINK_ONLY:x> (and the like): what matters is the name inside.
      set(name "${dep}")
      while(name MATCHES "^\\$<[A-Z_]+:(.*)>$")
        set(name "${CMAKE_MATCH_1}")
      endwhile()
      if(name MATCHES "^opencv_([a-z0-9_]+)$")
        list(APPEND components ${CMAKE_MATCH_1})
      elseif(NOT name MATCHES "^(smbc_[a-z_]+|smbc::[a-z_]+|Eigen3::Eigen|yaml-cpp|nlohmann_json::nlohmann_json|fmt::fmt|mosquitto|Threads::Threads)$")
        message(WARNING "smbc package: ${target} links '${dep}', which cmake/smbcConfig.cmake.in "
                        "does not find for the consumers of the installed package: add it there.")
      endif()
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES components)
  set(${out_var} ${components} PARENT_SCOPE)
endfunction()

# smbc_add_module(<module> [PUBLIC deps...] [PRIVATE deps...]): the library of one module folder:
# MODULE/src/*.cpp as the static library smbc_<module> (alias smbc::<module>), its public headers
# under MODULE/include/smbc/<module>/, C++20 as a usage requirement, the project's warnings kept
# private, and installed as smbc::<module>.
function(smbc_add_module module)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "PUBLIC;PRIVATE")
  set(target smbc_${module})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  add_library(${target} ${sources})
  add_library(smbc::${module} ALIAS ${target})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC ${arg_PUBLIC} PRIVATE ${arg_PRIVATE} $<BUILD_INTERFACE:smbc_warnings>)
  smbc_install_library(${target} ${module})
endfunction()
