cmake_minimum_required(VERSION 3.16)
project(mfrod VERSION 0.1.0 LANGUAGES C)

option(MFROD_WERROR "Treat warnings as errors (CI)" OFF)
option(MFROD_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(PkgConfig REQUIRED)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
pkg_check_modules(CMOCKA IMPORTED_TARGET cmocka)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)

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

file(GLOB MFROD_SOURCES CONFIGURE_DEPENDS
     src/*.c src/model/*.c src/basis/*.c src/physics/*.c src/solver/*.c src/analytic/*.c src/io/*.c)
add_library(mfrod_core STATIC ${MFROD_SOURCES})
target_include_directories(mfrod_core PUBLIC include src)
# GSL's CBLAS symbols come from OpenBLAS; GSL's own libgslcblas is not linked.
target_link_libraries(mfrod_core PUBLIC PkgConfig::FYAML PkgConfig::LAPACKE PkgConfig::OPENBLAS PkgConfig::CJSON m)
target_include_directories(mfrod_core PUBLIC ${GSL_INCLUDE_DIRS})
target_link_libraries(mfrod_core PUBLIC gsl)

file(GLOB MFROD_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.c)
add_executable(mfrod ${MFROD_CLI_SOURCES})
target_link_libraries(mfrod PRIVATE mfrod_core)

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
endif()
# Command-line tests: the program as users and the acceptance checks run it.
file(GLOB MFROD_CLI_TESTS CONFIGURE_DEPENDS tests/cli/*.sh)
foreach(t ${MFROD_CLI_TESTS})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME cli_${name} COMMAND bash ${t} $<TARGET_FILE:mfrod> ${CMAKE_SOURCE_DIR})
endforeach()
