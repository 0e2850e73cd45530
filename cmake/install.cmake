# `cmake --install BUILD --prefix PREFIX` puts in place: PREFIX/bin/thermodem, the static
# libraries and public headers with a CMake package (find_package(thermodem) gives
# thermodem::thermodem_core), and the Python package in PREFIX/${THERMODEM_PYTHON_DIR}.
include(CMakePackageConfigHelpers)
set(THERMODEM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/thermodem)
set(THERMODEM_INCLUDE_DIR ${CMAKE_INSTALL_INCLUDEDIR}/thermodem-${PROJECT_VERSION})

install(TARGETS thermodem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS thermodem_core EXPORT thermodemTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# the public header and the library headers it includes (the engine's types)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/thermodem DESTINATION ${THERMODEM_INCLUDE_DIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/ DESTINATION ${THERMODEM_INCLUDE_DIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "app" EXCLUDE)
install(EXPORT thermodemTargets NAMESPACE thermodem:: DESTINATION ${THERMODEM_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/thermodemConfig.cmake.in
  ${CMAKE_BINARY_DIR}/thermodemConfig.cmake INSTALL_DESTINATION ${THERMODEM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/thermodemConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/thermodemConfig.cmake
        ${CMAKE_BINARY_DIR}/thermodemConfigVersion.cmake DESTINATION ${THERMODEM_CMAKE_DIR})
if(TARGET thermodem_python)
  install(DIRECTORY ${CMAKE_BINARY_DIR}/python/thermodem DESTINATION ${THERMODEM_PYTHON_DIR}
          PATTERN "__pycache__" EXCLUDE)
endif()
