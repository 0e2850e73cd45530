# The Python package `thermodem`: the pure-Python modules and the compiled module _core
# (pybind11), assembled in BUILD/python/thermodem (importable with PYTHONPATH=BUILD/python).
# Not built in the sanitizer builds (an ASan library cannot load into the interpreter).
if(CMAKE_BUILD_TYPE MATCHES "^(Asan|Tsan|Fuzz)$")
  return()
endif()
# Debian's interpreter (its python3-* packages: numpy, matplotlib, pytest), unless one is given
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
set(THERMODEM_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE) # for tests/python

pybind11_add_module(thermodem_python MODULE NO_EXTRAS src/bindings.cpp)
target_link_libraries(thermodem_python PRIVATE thermodem_app)
set_target_properties(thermodem_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/thermodem)

file(GLOB THERMODEM_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/thermodem/*.py)
set(copied)
foreach(src ${THERMODEM_PY_SOURCES})
  get_filename_component(name ${src} NAME)
  set(dst ${CMAKE_BINARY_DIR}/python/thermodem/${name})
  add_custom_command(OUTPUT ${dst} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${dst}
                     DEPENDS ${src} COMMENT "python/thermodem/${name}")
  list(APPEND copied ${dst})
endforeach()
add_custom_target(thermodem_python_files ALL DEPENDS ${copied})
add_dependencies(thermodem_python thermodem_python_files)
