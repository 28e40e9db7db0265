# Glissoir solver core: one set of C++17 sources built two ways.
#  - natively (g++): the core library, GoogleTest unit tests under ctest, the native benchmark;
#  - with emscripten (emcmake): the same core plus the C ABI, linked to web/src/wasm-build/glissoir.{js,wasm}.
cmake_minimum_required(VERSION 3.20)
project(glissoir VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# -DGLISSOIR_SANITIZE=ON (build/asan, scripts/setup.mjs --native): the native core and its GoogleTests under
# AddressSanitizer + UndefinedBehaviorSanitizer, -O1 -g, asserts live (Debug: eigen_assert checks every index too).
# Any report stops the test with a non-zero exit (wasm/tests/sanitizer_options.cpp), so ctest fails.
option(GLISSOIR_SANITIZE "Build the native core and its tests with ASan + UBSan" OFF)
if(NOT CMAKE_BUILD_TYPE)
  if(GLISSOIR_SANITIZE)
    set(CMAKE_BUILD_TYPE Debug)
  else()
    set(CMAKE_BUILD_TYPE Release)
  endif()
endif()
if(GLISSOIR_SANITIZE)
  if(EMSCRIPTEN)
    message(FATAL_ERROR "GLISSOIR_SANITIZE is for the native build only")
  endif()
  set(GLISSOIR_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  # After the build type's flags, so -O1 wins over Release's -O3 if both are given.
  add_compile_options(${GLISSOIR_SANITIZER_FLAGS} -O1 -g)
  add_link_options(${GLISSOIR_SANITIZER_FLAGS})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Every .cpp of the core, one per algorithm: a new file joins the core library (native and WASM) and the
# EIGEN_RUNTIME_NO_MALLOC binary below without being listed.
file(GLOB GLISSOIR_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/wasm/src/core/*.cpp)
add_library(glissoir_core STATIC ${GLISSOIR_CORE_SOURCES} ${CMAKE_SOURCE_DIR}/wasm/src/api/glissoir_api.cpp)
target_include_directories(glissoir_core PUBLIC ${CMAKE_SOURCE_DIR}/wasm/src)
target_link_libraries(glissoir_core PUBLIC Eigen3::Eigen)
target_compile_definitions(glissoir_core PUBLIC GLISSOIR_VERSION="${PROJECT_VERSION}")
if(EMSCRIPTEN)
  target_compile_definitions(glissoir_core PUBLIC GLISSOIR_BUILD="wasm32-emscripten-${CMAKE_BUILD_TYPE}")
elseif(GLISSOIR_SANITIZE)
  target_compile_definitions(glissoir_core PUBLIC GLISSOIR_BUILD="native-${CMAKE_CXX_COMPILER_ID}-${CMAKE_BUILD_TYPE}-asan-ubsan")
else()
  target_compile_definitions(glissoir_core PUBLIC GLISSOIR_BUILD="native-${CMAKE_CXX_COMPILER_ID}-${CMAKE_BUILD_TYPE}")
endif()
target_compile_options(glissoir_core PRIVATE -Wall -Wextra)
if(EMSCRIPTEN)
  # WASM SIMD (Node 20, Chromium): Eigen vectorises its products with it, as it does with SSE2 natively.
  target_compile_options(glissoir_core PUBLIC -msimd128)
endif()

if(EMSCRIPTEN)
  # The explicit export list of the C ABI (wasm/src/api/glissoir_api.h). Keep it in step with the header.
  file(STRINGS ${CMAKE_SOURCE_DIR}/wasm/src/api/exports.txt GLISSOIR_EXPORTS REGEX "^_")
  # The list is read at configure time: an edit of exports.txt must re-run the configure step.
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/wasm/src/api/exports.txt)
  string(REPLACE ";" "," GLISSOIR_EXPORTS "${GLISSOIR_EXPORTS}")
  add_executable(glissoir_wasm ${CMAKE_SOURCE_DIR}/wasm/src/api/wasm_main.cpp)
  target_link_libraries(glissoir_wasm PRIVATE glissoir_core)
  set_target_properties(glissoir_wasm PROPERTIES
    OUTPUT_NAME glissoir
    SUFFIX ".js"
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_SOURCE_DIR}/web/src/wasm-build
    LINK_DEPENDS ${CMAKE_SOURCE_DIR}/wasm/src/api/exports.txt)
  # -O3 runs binaryen's wasm-opt -O3 at link. Its inlining of functions that have one caller (solve_box_qp,
  # pose_moments... into FastSolver::solve_sliders) makes one huge function that V8's optimising compiler handles
  # badly: on the 5,220-frame bench the fast solve took 0.49 s with it and 0.38 s without (native 0.30 s), the
  # same as not running wasm-opt at all (-O1 link). The rest of -O3 is kept.
  target_link_options(glissoir_wasm PRIVATE
    -O3 -msimd128
    -sBINARYEN_EXTRA_PASSES=--one-caller-inline-max-function-size=0
    --no-entry
    -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createGlissoirModule
    -sENVIRONMENT=web,worker,node
    -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=2GB -sINITIAL_MEMORY=32MB
    -sNODEJS_CATCH_EXIT=0 -sNODEJS_CATCH_REJECTION=0
    "-sEXPORTED_FUNCTIONS=[${GLISSOIR_EXPORTS}]"
    "-sEXPORTED_RUNTIME_METHODS=['HEAPF32','HEAPF64','HEAP32','HEAPU8','UTF8ToString','stringToUTF8','lengthBytesUTF8']")
  # The WASM SIMD kernels against their plain C++ path, run in Node: ctest --test-dir build/wasm.
  enable_testing()
  add_executable(glissoir_kernel_simd_check ${CMAKE_SOURCE_DIR}/wasm/tests/dense_kernels_simd_check.cpp)
  target_include_directories(glissoir_kernel_simd_check PRIVATE ${CMAKE_SOURCE_DIR}/wasm/src)
  target_compile_options(glissoir_kernel_simd_check PRIVATE -msimd128 -Wall -Wextra)
  target_link_options(glissoir_kernel_simd_check PRIVATE -O3 -msimd128 -sSINGLE_FILE=1 -sENVIRONMENT=node)
  # CommonJS glue: package.json's "type": "module" would make Node read a .js as an ES module.
  set_target_properties(glissoir_kernel_simd_check PROPERTIES SUFFIX ".cjs")
  add_test(NAME dense_kernels_simd_check COMMAND glissoir_kernel_simd_check)
  # The glue has no TypeScript declarations: ship our hand-written ones beside it.
  add_custom_command(TARGET glissoir_wasm POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_SOURCE_DIR}/wasm/src/api/glissoir-glue.d.ts
            ${CMAKE_SOURCE_DIR}/web/src/wasm-build/glissoir.d.ts)
else()
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB GLISSOIR_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/wasm/tests/*_test.cpp)
  if(GLISSOIR_SANITIZE)
    # The sanitizers' default options (halt on the first report, leaks included), linked into every test binary.
    set(GLISSOIR_SANITIZER_OPTIONS ${CMAKE_SOURCE_DIR}/wasm/tests/sanitizer_options.cpp)
  endif()
  add_executable(glissoir_tests ${GLISSOIR_TEST_SOURCES} ${GLISSOIR_SANITIZER_OPTIONS})
  target_link_libraries(glissoir_tests PRIVATE glissoir_core GTest::gtest_main)
  target_compile_definitions(glissoir_tests PRIVATE GLISSOIR_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
  gtest_discover_tests(glissoir_tests DISCOVERY_TIMEOUT 60)

  # The core once more with EIGEN_RUNTIME_NO_MALLOC, to prove the fast solver allocates nothing while solving.
  # Not under the sanitizers: it counts allocations, and a second sanitized core would double build/asan's build.
  if(NOT GLISSOIR_SANITIZE)
    add_executable(glissoir_no_malloc_tests ${CMAKE_SOURCE_DIR}/wasm/tests/no_malloc_check.cpp ${GLISSOIR_CORE_SOURCES})
    target_include_directories(glissoir_no_malloc_tests PRIVATE ${CMAKE_SOURCE_DIR}/wasm/src ${CMAKE_SOURCE_DIR}/wasm/tests)
    target_link_libraries(glissoir_no_malloc_tests PRIVATE Eigen3::Eigen GTest::gtest_main)
    target_compile_definitions(glissoir_no_malloc_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
    target_compile_options(glissoir_no_malloc_tests PRIVATE -UNDEBUG)  # eigen_assert must be live for the check
    gtest_discover_tests(glissoir_no_malloc_tests DISCOVERY_TIMEOUT 60)
  endif()

  file(GLOB GLISSOIR_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/wasm/bench/*.cpp)
  if(GLISSOIR_BENCH_SOURCES AND NOT GLISSOIR_SANITIZE)  # timings under the sanitizers would mean nothing
    add_executable(glissoir_bench ${GLISSOIR_BENCH_SOURCES})
    target_link_libraries(glissoir_bench PRIVATE glissoir_core)
  endif()
endif()
