# gesturetrace: ray-traced hand-gesture animation and decoding (Smith & Yin, "Efficient Hand Gesture
# Rendering and Decoding Using A Simple Gesture Library"). One library per module under src/, one
# command (build/gesturetrace), tests under tests/<module>/, authoring and benchmark programs in tools/.
cmake_minimum_required(VERSION 3.25)
project(gesturetrace VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GT_BUILD_TOOLS "Build tools/ programs" ON)
option(GT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GT_FUZZ "Build libFuzzer targets (needs clang)" OFF)

if(GT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(embree 3 CONFIG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
find_package(Imath CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)

# Debian's exported OpenImageIO target names /usr/include/opencv4, which does not exist unless
# libopencv-core-dev is installed; CMake's generate step fails on it. Drop the missing path.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
if(_oiio_inc)
  set(_oiio_kept)
  foreach(_d IN LISTS _oiio_inc)
    if(EXISTS "${_d}")
      list(APPEND _oiio_kept "${_d}")
    endif()
  endforeach()
  set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_kept}")
endif()

set(GT_WARNINGS -Wall -Wextra -Wno-missing-field-initializers)

# gt_module(NAME DEPS...): a static library from src/NAME/*.cpp, include root src/.
function(gt_module name)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT _src)  # a module still being written: header-only for now
    add_library(gt_${name} INTERFACE)
    target_include_directories(gt_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_link_libraries(gt_${name} INTERFACE ${ARGN})
    return()
  endif()
  add_library(gt_${name} STATIC ${_src})
  target_include_directories(gt_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_options(gt_${name} PRIVATE ${GT_WARNINGS})
  target_link_libraries(gt_${name} PUBLIC ${ARGN})
endfunction()

# The module graph (docs/architecture.md; checked by tests/decode/module_boundary_test.cpp): common is
# used by all; the decoder uses common only (positions in, labels out, paper section 5), so does the
# denoiser (buffers in, buffers out); render never sees file formats; formats never composes a scene; pipeline composes everything; app parses arguments.
gt_module(common   Imath::Imath nlohmann_json::nlohmann_json)
gt_module(hand     gt_common Imath::Imath)
gt_module(motion   gt_hand gt_common nlohmann_json::nlohmann_json)
gt_module(decode   gt_common Imath::Imath nlohmann_json::nlohmann_json)
gt_module(denoise  gt_common TBB::tbb)
gt_module(render   gt_hand gt_common embree TBB::tbb OpenImageIO::OpenImageIO Imath::Imath)
gt_module(formats  gt_render gt_hand gt_common TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
                   OpenImageIO::OpenImageIO OpenEXR::OpenEXR OpenEXR::OpenEXRCore)
gt_module(pipeline gt_denoise gt_formats gt_render gt_motion gt_decode gt_hand gt_common TBB::tbb)

# The command: main.cpp over gt_app (the subcommands' argument parsing, also linked by tests/app).
file(GLOB _app_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/app/*.cpp)
list(REMOVE_ITEM _app_src ${CMAKE_CURRENT_SOURCE_DIR}/src/app/main.cpp)
add_library(gt_app STATIC ${_app_src})
target_include_directories(gt_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(gt_app PRIVATE ${GT_WARNINGS})
target_link_libraries(gt_app PUBLIC gt_pipeline CLI11::CLI11 TBB::tbb Threads::Threads)
add_executable(gesturetrace src/app/main.cpp)
target_compile_options(gesturetrace PRIVATE ${GT_WARNINGS})
target_link_libraries(gesturetrace PRIVATE gt_app)
target_compile_definitions(gesturetrace PRIVATE GT_VERSION="${PROJECT_VERSION}")

if(GT_BUILD_TOOLS)
  add_subdirectory(tools)
endif()

if(GT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Fuzzing (tests/fuzz/): libFuzzer targets when GT_FUZZ is ON (clang); otherwise, with the tests, a
# replay of the seed corpus and the kept crash inputs through the same entry points (no libFuzzer).
if(GT_FUZZ OR GT_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
