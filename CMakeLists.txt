cmake_minimum_required(VERSION 3.16)
project(mfrod VERSION 0.1.0 LANGUAGES C)

option(MFROD_WERROR "Treat warnings as errors (CI)" OFF)
option(MFROD_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
pkg_check_modules(CMOCKA IMPORTED_TARGET cmocka)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
# SuiteSparse's KLU (the sparse LU of systems of lines): Debian's 5.x ships no pkg-config file.
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(KLU_LIBRARY klu REQUIRED)
add_library(mfrod_klu INTERFACE)
target_include_directories(mfrod_klu INTERFACE ${KLU_INCLUDE_DIR})
target_link_libraries(mfrod_klu INTERFACE ${KLU_LIBRARY})

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes)
if(MFROD_WERROR)
  add_compile_options(-Werror)
endif()
if(MFROD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
# _POSIX_C_SOURCE for mkdir/rename/isatty/clock_gettime in a strict C11 build.
add_compile_definitions(_POSIX_C_SOURCE=200809L)

# Every library source: src/*.c and each module folder but the command line's (src/cli/, and
# src/sweep/: `mfrod sweep`, built on the public API only).
file(GLOB MFROD_SOURCES CONFIGURE_DEPENDS src/*.c src/*/*.c)
list(FILTER MFROD_SOURCES EXCLUDE REGEX "/src/(cli|sweep)/")
# The library is compiled once, with hidden symbols: only what include/mfrod.h marks MF_API is
# exported by libmfrod.so. The same objects make mfrod_core (static, every internal symbol
# reachable: the CLI, tests and benchmarks link it), libmfrod.so and libmfrod.a (installed).
add_library(mfrod_objects OBJECT ${MFROD_SOURCES})
# The lines of a system are solved side by side (src/solver/system*.c) when OpenMP is there.
find_package(OpenMP COMPONENTS C)
set_target_properties(mfrod_objects PROPERTIES C_VISIBILITY_PRESET hidden)
target_include_directories(mfrod_objects PUBLIC include src ${GSL_INCLUDE_DIRS})
target_link_libraries(mfrod_objects PUBLIC PkgConfig::FYAML PkgConfig::LAPACKE PkgConfig::OPENBLAS PkgConfig::CJSON
                      mfrod_klu)
if(OpenMP_C_FOUND)
  target_link_libraries(mfrod_objects PUBLIC OpenMP::OpenMP_C)
endif()
# GSL's CBLAS symbols come from OpenBLAS; GSL's own libgslcblas is not linked.
set(MFROD_DEPS PkgConfig::FYAML PkgConfig::LAPACKE PkgConfig::OPENBLAS PkgConfig::CJSON mfrod_klu gsl m)
if(OpenMP_C_FOUND)
  list(APPEND MFROD_DEPS OpenMP::OpenMP_C)
endif()

add_library(mfrod_core STATIC $<TARGET_OBJECTS:mfrod_objects>)
target_include_directories(mfrod_core PUBLIC include src ${GSL_INCLUDE_DIRS})
target_link_libraries(mfrod_core PUBLIC ${MFROD_DEPS})

add_library(mfrod_shared SHARED $<TARGET_OBJECTS:mfrod_objects>)
set_target_properties(mfrod_shared PROPERTIES OUTPUT_NAME mfrod EXPORT_NAME mfrod
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(mfrod_shared PRIVATE ${MFROD_DEPS})
if(NOT MFROD_SANITIZE)
  target_link_options(mfrod_shared PRIVATE -Wl,--no-undefined)
endif()

add_library(mfrod_static STATIC $<TARGET_OBJECTS:mfrod_objects>)
set_target_properties(mfrod_static PROPERTIES OUTPUT_NAME mfrod EXPORT_NAME mfrod_static)
# What a program linking libmfrod.a needs, by plain library name (the installed package must not
# name this machine's paths).
target_link_libraries(mfrod_static INTERFACE
  ${FYAML_LIBRARIES} ${LAPACKE_LIBRARIES} ${OPENBLAS_LIBRARIES} ${CJSON_LIBRARIES} klu gsl m
  $<$<BOOL:${OpenMP_C_FOUND}>:gomp>)
foreach(lib mfrod_shared mfrod_static)
  target_include_directories(${lib} INTERFACE $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endforeach()

# The API example, built against the shared library as a user would (tests/cli/install.sh builds
# it again against the installed one).
add_executable(api_catenary examples/api/catenary.c)
target_link_libraries(api_catenary PRIVATE mfrod_shared)

# The program is a user of the public API: it links the static library as an installed program
# would, which gives it include/ only (src/cli/ includes mfrod.h and its own headers:
# tests/cli/public_api.sh). `mfrod sweep` (src/sweep/) is part of the program, on the same API.
file(GLOB MFROD_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.c src/sweep/*.c)
add_executable(mfrod ${MFROD_CLI_SOURCES})
target_link_libraries(mfrod PRIVATE mfrod_static)
# `mfrod sweep` across machines (docs/sweeps.md) when MPI is there; without it, one machine only.
find_package(MPI COMPONENTS C QUIET)
if(MPI_C_FOUND)
  target_link_libraries(mfrod PRIVATE MPI::MPI_C)
  set_property(SOURCE src/sweep/mpi.c APPEND PROPERTY COMPILE_DEFINITIONS MFROD_HAVE_MPI)
endif()

# Benchmarks (run by `make bench`, never by the tests).
file(GLOB MFROD_BENCH CONFIGURE_DEPENDS bench/bench_*.c)
foreach(b ${MFROD_BENCH})
  get_filename_component(name ${b} NAME_WE)
  add_executable(${name} ${b})
  target_link_libraries(${name} PRIVATE mfrod_core)
endforeach()

enable_testing()
if(CMOCKA_FOUND)
  file(GLOB MFROD_TESTS CONFIGURE_DEPENDS tests/test_*.c)
  foreach(t ${MFROD_TESTS})
    get_filename_component(name ${t} NAME_WE)
    add_executable(${name} ${t} tests/support.c)
    target_link_libraries(${name} PRIVATE mfrod_core PkgConfig::CMOCKA)
    target_compile_definitions(${name} PRIVATE MFROD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    add_test(NAME ${name} COMMAND ${name})
  endforeach()
  # The error estimate's heavy effectivity cases (tests/test_estimate.c, argument "slow").
  add_test(NAME test_estimate_slow COMMAND test_estimate slow)
  set_tests_properties(test_estimate_slow PROPERTIES LABELS slow)
  # The laid line's Newton table with the stage at every node count (tests/test_seabed_newton.c).
  add_test(NAME test_seabed_newton_slow COMMAND test_seabed_newton slow)
  set_tests_properties(test_seabed_newton_slow PROPERTIES LABELS slow)
endif()
# Command-line tests: the program as users and the acceptance checks run it.
file(GLOB MFROD_CLI_TESTS CONFIGURE_DEPENDS tests/cli/*.sh)
foreach(t ${MFROD_CLI_TESTS})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME cli_${name} COMMAND bash ${t} $<TARGET_FILE:mfrod> ${CMAKE_SOURCE_DIR})
endforeach()
# Static analysis of the sources does not depend on the build: the plain build runs it, the
# sanitizer build (ctest -LE slow) does not.
if(TEST cli_clang_tidy)
  set_tests_properties(cli_clang_tidy PROPERTIES LABELS slow)
endif()

# ---- install: `make install [PREFIX=/usr/local]` or `cmake --install build --prefix DIR` ------
# The header, libmfrod.so and libmfrod.a, the program, lib/pkgconfig/mfrod.pc and
# lib/cmake/mfrod/ (targets mfrod::mfrod and mfrod::mfrod_static). Both package files find the
# prefix from where they are, so the tree can be installed under any --prefix.
install(FILES include/mfrod.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS mfrod_shared mfrod_static EXPORT mfrodTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS mfrod RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(MFROD_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  set(MFROD_PC_LIBDIR "${CMAKE_INSTALL_FULL_LIBDIR}")
  set(MFROD_PC_INCLUDEDIR "${CMAKE_INSTALL_FULL_INCLUDEDIR}")
else()
  file(RELATIVE_PATH MFROD_PC_UP "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
  string(REGEX REPLACE "/$" "" MFROD_PC_UP "${MFROD_PC_UP}")
  set(MFROD_PC_PREFIX "\${pcfiledir}/${MFROD_PC_UP}")
  set(MFROD_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
  set(MFROD_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
# The static library's OpenMP runtime (the lines of a system are solved side by side).
set(MFROD_PC_OPENMP "")
if(OpenMP_C_FOUND)
  set(MFROD_PC_OPENMP "-lgomp")
endif()
configure_file(mfrod.pc.in ${CMAKE_BINARY_DIR}/mfrod.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/mfrod.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

set(MFROD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mfrod)
install(EXPORT mfrodTargets NAMESPACE mfrod:: DESTINATION ${MFROD_CMAKE_DIR})
configure_package_config_file(cmake/mfrodConfig.cmake.in ${CMAKE_BINARY_DIR}/mfrodConfig.cmake
                              INSTALL_DESTINATION ${MFROD_CMAKE_DIR})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/mfrodConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/mfrodConfig.cmake ${CMAKE_BINARY_DIR}/mfrodConfigVersion.cmake
        DESTINATION ${MFROD_CMAKE_DIR})
