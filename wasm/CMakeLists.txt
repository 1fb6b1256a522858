# MoCon Web compute core: MuJoCo 2.2.2 (static) + our C++ core, built twice
# from the same sources:
#   native (g++):        GoogleTest binary + the native tool used by benchmarks
#                        and the native/wasm cross-checks
#   wasm (emcmake):      mocon_core.js + mocon_core.wasm (ES module) for the
#                        browser Workers and Node worker_threads
# MuJoCo's own CMake is not used: it installs exports, FetchContents its
# dependencies and find_library()s libm, none of which suits a static or an
# emscripten build. The source lists below are the whole recipe.
cmake_minimum_required(VERSION 3.20)
project(mocon_core LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_C_STANDARD 11)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O3")
set(CMAKE_CXX_FLAGS_RELEASE "-O3")

get_filename_component(MOCON_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
set(MOCON_THIRD_PARTY "${MOCON_ROOT}/.cache/third_party" CACHE PATH
    "unpacked third-party sources (filled by scripts/setup.sh)")
set(TP "${MOCON_THIRD_PARTY}")
if(NOT EXISTS "${TP}/mujoco/include/mujoco/mujoco.h")
  message(FATAL_ERROR "MuJoCo sources not found in ${TP}/mujoco: run scripts/setup.sh")
endif()

# Both builds: no fused multiply-add contraction, no fast-math, so native and
# wasm round the same way wherever the source is the same.
set(MOCON_FP_FLAGS -ffp-contract=off -fno-fast-math)
if(EMSCRIPTEN)
  list(APPEND MOCON_FP_FLAGS -msimd128)
endif()

# ---- MuJoCo dependencies ----------------------------------------------------
# libccd needs a generated config header; double precision as MuJoCo expects.
set(CCD_GEN "${CMAKE_CURRENT_BINARY_DIR}/generated")
file(MAKE_DIRECTORY "${CCD_GEN}/ccd")
file(WRITE "${CCD_GEN}/ccd/config.h.tmp"
  "#ifndef __CCD_CONFIG_H__\n#define __CCD_CONFIG_H__\n#define CCD_DOUBLE\n#endif\n")
configure_file("${CCD_GEN}/ccd/config.h.tmp" "${CCD_GEN}/ccd/config.h" COPYONLY)

file(GLOB CCD_SRCS "${TP}/libccd/src/*.c")
file(GLOB QHULL_SRCS "${TP}/qhull/src/libqhull_r/*.c")
# qhull's library minus its command-line programs' printing helpers
list(FILTER QHULL_SRCS EXCLUDE REGEX "(userprintf_rbox_r|rboxlib_r)\\.c$")
file(GLOB MJ_ENGINE_SRCS "${TP}/mujoco/src/engine/*.c")
file(GLOB MJ_USER_SRCS "${TP}/mujoco/src/user/*.cc")
file(GLOB MJ_XML_SRCS "${TP}/mujoco/src/xml/*.cc")
set(MJ_DEP_CXX_SRCS
  "${TP}/tinyxml2/tinyxml2.cpp"
  "${TP}/lodepng/lodepng.cpp"
  "${TP}/tinyobjloader/tiny_obj_loader.cc")

add_library(mujoco_static STATIC
  ${MJ_ENGINE_SRCS} ${MJ_USER_SRCS} ${MJ_XML_SRCS}
  ${CCD_SRCS} ${QHULL_SRCS} ${MJ_DEP_CXX_SRCS}
  compat/mocon_qsort_r.c)
target_include_directories(mujoco_static
  PUBLIC "${TP}/mujoco/include"
  PRIVATE "${TP}/mujoco/src" "${CCD_GEN}" "${TP}/libccd/src"
          "${TP}/qhull/src/libqhull_r" "${TP}/qhull/src"
          "${TP}/tinyxml2" "${TP}/lodepng" "${TP}/tinyobjloader"
          "${CMAKE_CURRENT_SOURCE_DIR}/compat")
target_compile_definitions(mujoco_static
  PUBLIC MJ_STATIC
  PRIVATE CCD_STATIC_DEFINE _GNU_SOURCE _POSIX_C_SOURCE=200809L)
# One qsort_r for both builds (musl 1.2 in emscripten 3.1.6 has none, and
# glibc's is a different algorithm): the header renames qsort_r everywhere.
target_compile_options(mujoco_static PRIVATE
  ${MOCON_FP_FLAGS} -w
  "SHELL:-include ${CMAKE_CURRENT_SOURCE_DIR}/compat/mocon_compat.h")
# MuJoCo's XML reader uses C++ exceptions internally; our error handler
# throws through the engine's C frames, so those need unwind tables too.
target_compile_options(mujoco_static PRIVATE -fexceptions)

# ---- our core ---------------------------------------------------------------
file(GLOB MOCON_SRCS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc")
set(MOCON_CXX_FLAGS ${MOCON_FP_FLAGS} -fexceptions -Wall -Wextra)

if(EMSCRIPTEN)
  # ---- the wasm module ------------------------------------------------------
  # The module is our sources linked straight in (no archive, so nothing the
  # export list names can be dropped by the linker).
  add_executable(mocon_core ${MOCON_SRCS})
  target_include_directories(mocon_core PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/include")
  target_link_libraries(mocon_core PRIVATE mujoco_static)
  target_compile_options(mocon_core PRIVATE ${MOCON_CXX_FLAGS})
  set(MOCON_EXPORTS "${CMAKE_CURRENT_SOURCE_DIR}/exports.txt")
  file(STRINGS "${MOCON_EXPORTS}" MOCON_EXPORT_LIST REGEX "^_")
  string(REPLACE ";" "," MOCON_EXPORT_CSV "${MOCON_EXPORT_LIST}")
  target_link_options(mocon_core PRIVATE
    -O3 -msimd128 -fexceptions
    -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createMoconCore
    # 'node' is left out on purpose: with it the ES6 loader uses __dirname and
    # require(); Node hands the bytes in as wasmBinary instead.
    -sENVIRONMENT=web,worker
    --no-entry
    -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=16MB
    -sFILESYSTEM=0
    "-sEXPORTED_FUNCTIONS=${MOCON_EXPORT_CSV}"
    "-sEXPORTED_RUNTIME_METHODS=UTF8ToString,stringToUTF8,lengthBytesUTF8"
  )
  set_target_properties(mocon_core PROPERTIES SUFFIX ".js"
    LINK_DEPENDS "${MOCON_EXPORTS}")
else()
  # ---- native: tool for benchmarks/cross-checks, and GoogleTest ------------
  add_library(mocon STATIC ${MOCON_SRCS})
  target_include_directories(mocon PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
  target_link_libraries(mocon PUBLIC mujoco_static)
  target_compile_options(mocon PRIVATE ${MOCON_CXX_FLAGS})

  add_executable(mocon_native tools/mocon_native.cc)
  target_link_libraries(mocon_native PRIVATE mocon)
  target_compile_options(mocon_native PRIVATE ${MOCON_FP_FLAGS})

  find_package(GTest REQUIRED)
  file(GLOB NATIVE_TEST_SRCS CONFIGURE_DEPENDS "${MOCON_ROOT}/tests/native/*.cc")
  add_executable(mocon_native_tests ${NATIVE_TEST_SRCS})
  target_link_libraries(mocon_native_tests PRIVATE mocon GTest::gtest_main)
  target_compile_definitions(mocon_native_tests PRIVATE
    MOCON_MUJOCO_MODELS="${TP}/mujoco/model")
  enable_testing()
  include(GoogleTest)
  gtest_discover_tests(mocon_native_tests)
endif()
