# astromic_eigen: complex generalized eigensolver (LAPACK zggev / Eigen) and
# mode tracking. Static and position independent, so that solver plugin
# modules can link it.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(ASTROMIC_LAPACKE QUIET IMPORTED_TARGET lapacke)
endif()
if(NOT TARGET astromic_lapacke)
  add_library(astromic_lapacke INTERFACE)
  if(ASTROMIC_LAPACKE_FOUND)
    target_link_libraries(astromic_lapacke INTERFACE PkgConfig::ASTROMIC_LAPACKE)
  else()
    find_path(ASTROMIC_LAPACKE_INCLUDE_DIR lapacke.h REQUIRED)
    find_library(ASTROMIC_LAPACKE_LIBRARY lapacke REQUIRED)
    target_include_directories(astromic_lapacke INTERFACE ${ASTROMIC_LAPACKE_INCLUDE_DIR})
    target_link_libraries(astromic_lapacke INTERFACE ${ASTROMIC_LAPACKE_LIBRARY})
  endif()
  # zggev itself comes from the LAPACK that OpenBLAS provides.
  find_library(ASTROMIC_OPENBLAS_LIBRARY openblas REQUIRED)
  target_link_libraries(astromic_lapacke INTERFACE ${ASTROMIC_OPENBLAS_LIBRARY})
endif()

add_library(astromic_eigen STATIC complex_eigen.cpp mode_tracking.cpp blas_threads.cpp)
add_library(astromic::eigen ALIAS astromic_eigen)
# Hidden: plugin modules that link it must export only their entry symbols.
set_target_properties(astromic_eigen PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_compile_features(astromic_eigen PUBLIC cxx_std_20)
# Consumers include "eigen/complex_eigen.hpp" relative to framework/.
target_include_directories(astromic_eigen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(astromic_eigen PUBLIC astromic::sdk Eigen3::Eigen PRIVATE astromic_lapacke)
