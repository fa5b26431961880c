# The Python package `astromic` (pybind11). Optional: without pybind11 or the
# Python headers the rest builds and this says what is missing.
#
# Debian's interpreter is pinned: it is the one with python3-numpy, and a
# `python3` earlier on PATH may be another interpreter without it.
set(ASTROMIC_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
    "Python interpreter the module is built for")
set(Python_EXECUTABLE ${ASTROMIC_PYTHON_EXECUTABLE})
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "astromic: Python module not built (needs ${ASTROMIC_PYTHON_EXECUTABLE}, "
                 "python3-dev and pybind11-dev; scripts/install-deps installs them)")
  set(ASTROMIC_PYTHON_MODULE_BUILT OFF PARENT_SCOPE)
  return()
endif()
execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy"
                RESULT_VARIABLE astromic_numpy_missing OUTPUT_QUIET ERROR_QUIET)
if(astromic_numpy_missing)
  message(STATUS "astromic: Python module not built (${Python_EXECUTABLE} has no numpy; "
                 "install python3-numpy)")
  set(ASTROMIC_PYTHON_MODULE_BUILT OFF PARENT_SCOPE)
  return()
endif()
set(ASTROMIC_PYTHON_MODULE_BUILT ON PARENT_SCOPE)
set(ASTROMIC_PYTHON_EXECUTABLE_FOUND ${Python_EXECUTABLE} PARENT_SCOPE)

# The package in the build tree: build/python/astromic (PYTHONPATH=build/python).
set(package_dir ${CMAKE_BINARY_DIR}/python/astromic)
pybind11_add_module(astromic_python MODULE NO_EXTRAS src/module.cpp)
set_target_properties(astromic_python PROPERTIES OUTPUT_NAME _astromic
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(astromic_python PRIVATE astromic_framework)
add_dependencies(astromic_python astromic_plugins)

set(package_sources __init__.py _errors.py)
foreach(file IN LISTS package_sources)
  configure_file(astromic/${file} ${package_dir}/${file} COPYONLY)
endforeach()
# Where the package finds the plugins: the build's folder here, the install's
# when installed.
file(RELATIVE_PATH ASTROMIC_PYTHON_PLUGIN_REL ${package_dir} ${ASTROMIC_PLUGIN_OUTPUT_DIR})
configure_file(astromic/_paths.py.in ${package_dir}/_paths.py @ONLY)

# Installed into the interpreter's site directory under the install prefix.
# Debian's interpreter reads <prefix>/lib/python3.X/dist-packages (e.g.
# /usr/local); other builds read site-packages.
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
          "import sys, sysconfig; v = sys.version_info; d = 'dist-packages' if 'deb_system' in sysconfig.get_scheme_names() else 'site-packages'; print(f'lib/python{v.major}.{v.minor}/{d}')"
  OUTPUT_VARIABLE astromic_site_relative OUTPUT_STRIP_TRAILING_WHITESPACE)
set(ASTROMIC_PYTHON_INSTALL_DIR ${astromic_site_relative} CACHE STRING
    "Python site directory, relative to CMAKE_INSTALL_PREFIX")
file(RELATIVE_PATH ASTROMIC_PYTHON_PLUGIN_REL /prefix/${ASTROMIC_PYTHON_INSTALL_DIR}/astromic
     /prefix/${ASTROMIC_INSTALL_PLUGIN_DIR})
configure_file(astromic/_paths.py.in ${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py @ONLY)
file(RELATIVE_PATH astromic_lib_rel /prefix/${ASTROMIC_PYTHON_INSTALL_DIR}/astromic
     /prefix/${CMAKE_INSTALL_LIBDIR})
set_target_properties(astromic_python PROPERTIES INSTALL_RPATH "$ORIGIN/${astromic_lib_rel}")
install(TARGETS astromic_python LIBRARY DESTINATION ${ASTROMIC_PYTHON_INSTALL_DIR}/astromic)
install(FILES astromic/__init__.py astromic/_errors.py ${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py
        DESTINATION ${ASTROMIC_PYTHON_INSTALL_DIR}/astromic)
