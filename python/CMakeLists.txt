# The Python module `hopper` (docs/python.md): a package hopper/ holding the pure-Python part
# (__init__.py) and the compiled pybind11 extension hopper/_core, assembled in
# ${CMAKE_BINARY_DIR}/python so that `PYTHONPATH=build/python /usr/bin/python3 -c "import hopper"`
# works from the build tree; `cmake --install` puts the package into the interpreter's
# site-packages layout under the prefix (HOPPER_PYTHON_INSTALL_DIR).

# Debian's interpreter by default: it has python3-numpy; the `python3` first on PATH may be
# another interpreter without NumPy.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is for")
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module NumPy)
if(NOT Python3_FOUND)
  message(STATUS "Python module not built: no Python 3 with development files and NumPy "
                 "(Python3_EXECUTABLE=${Python3_EXECUTABLE}; Debian: python3-dev python3-numpy)")
  return()
endif()
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "Python module not built: pybind11 not found (Debian: pybind11-dev)")
  return()
endif()
message(STATUS "Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}, NumPy "
               "${Python3_NumPy_VERSION}, pybind11 ${pybind11_VERSION})")

set(HOPPER_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
file(GLOB HOPPER_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(hopper_python MODULE NO_EXTRAS ${HOPPER_PYTHON_SOURCES})
target_link_libraries(hopper_python PRIVATE hopper::hopper)
target_compile_options(hopper_python PRIVATE ${HOPPER_WARNINGS})
set_target_properties(hopper_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${HOPPER_PYTHON_DIR}/hopper)

# The pure-Python part, copied next to the extension at every build.
file(GLOB HOPPER_PYTHON_PACKAGE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hopper/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/hopper/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/hopper/py.typed)
set(HOPPER_PYTHON_PACKAGE_COPIES)
foreach(src ${HOPPER_PYTHON_PACKAGE})
  get_filename_component(name ${src} NAME)
  set(dst ${HOPPER_PYTHON_DIR}/hopper/${name})
  add_custom_command(OUTPUT ${dst} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${dst}
                     DEPENDS ${src} COMMENT "python/hopper/${name}")
  list(APPEND HOPPER_PYTHON_PACKAGE_COPIES ${dst})
endforeach()
add_custom_target(hopper_python_package ALL DEPENDS ${HOPPER_PYTHON_PACKAGE_COPIES})
add_dependencies(hopper_python hopper_python_package hopper_version_stamp)

# Install: <prefix>/lib/python3.X/site-packages/hopper (the interpreter's posix_prefix layout).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
          "import sysconfig; print(sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '.', 'base': '.'}))"
  OUTPUT_VARIABLE HOPPER_PYTHON_DEFAULT_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REGEX REPLACE "^\\./" "" HOPPER_PYTHON_DEFAULT_INSTALL_DIR
                     "${HOPPER_PYTHON_DEFAULT_INSTALL_DIR}")
set(HOPPER_PYTHON_INSTALL_DIR ${HOPPER_PYTHON_DEFAULT_INSTALL_DIR}
    CACHE STRING "Python package folder, relative to the install prefix")
install(TARGETS hopper_python LIBRARY DESTINATION ${HOPPER_PYTHON_INSTALL_DIR}/hopper)
install(FILES ${HOPPER_PYTHON_PACKAGE} DESTINATION ${HOPPER_PYTHON_INSTALL_DIR}/hopper)

if(HOPPER_BUILD_TESTS)
  # pytest suites, one ctest test per file, run with the interpreter the module is built for.
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
                  RESULT_VARIABLE HOPPER_NO_PYTEST OUTPUT_QUIET ERROR_QUIET)
  if(HOPPER_NO_PYTEST)
    message(STATUS "Python tests not registered: pytest missing for ${Python3_EXECUTABLE} "
                   "(Debian: python3-pytest)")
  else()
    file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/python_tests)  # pytest's --basetemp parent
    file(GLOB HOPPER_PYTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
    foreach(test_file ${HOPPER_PYTESTS})
      get_filename_component(name ${test_file} NAME_WE)
      add_test(NAME python.${name}
               COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                       --basetemp=${CMAKE_BINARY_DIR}/python_tests/${name} ${test_file}
               WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
      set_tests_properties(python.${name} PROPERTIES TIMEOUT 600 ENVIRONMENT
        "PYTHONPATH=${HOPPER_PYTHON_DIR};HOPPER_CLI=$<TARGET_FILE:hopper>;HOPPER_SOURCE_DIR=${CMAKE_SOURCE_DIR};HOPPER_BUILD_DIR=${CMAKE_BINARY_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
    endforeach()
  endif()
  # The installed package imports from its site-packages folder.
  add_test(NAME python.installed_package_imports
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                   -DWORK_DIR=${CMAKE_BINARY_DIR}/python_install_test
                   -DPYTHON=${Python3_EXECUTABLE} -DSITE_DIR=${HOPPER_PYTHON_INSTALL_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(python.installed_package_imports PROPERTIES TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "floquet 0\\.7486")
endif()
