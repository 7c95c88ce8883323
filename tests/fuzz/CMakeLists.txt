# Fuzz targets for every input loader (issue 6). Two builds of the same entry points
# (LLVMFuzzerTestOneInput in tests/fuzz/fuzz_<target>.cpp):
#   GT_FUZZ=ON (clang):   build-fuzz/tests/fuzz/fuzz_<target>, libFuzzer + ASan + UBSan (tools/fuzz-smoke.sh)
#   tests (any compiler): fuzz_replay_<target> replays corpus/<target>/ and regressions/<target>/ as
#                         ctest fuzz.replay.<target>, so every kept crash input stays fixed in CI.
# The list stays on one line: tools/fuzz-smoke.sh and tools/fuzz-soak.sh read it with sed.
set(GT_FUZZ_TARGETS scene gesture_library decoding_library gltf landmark_csv keypoint_csv render_sections sequence denoise_frame dataset_sections)

# The fuzz slice: only the sources the loaders use, compiled with coverage instrumentation for the
# libFuzzer build: the renderer proper (Embree, integrator) is not input parsing and would only slow it.
# The normal build checks the list (fuzz.slice_covers_replays below), so a loader that starts calling
# another file fails there, not only in CI's last stage.
file(GLOB _slice CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/common/*.cpp ${PROJECT_SOURCE_DIR}/src/hand/*.cpp ${PROJECT_SOURCE_DIR}/src/motion/*.cpp
     ${PROJECT_SOURCE_DIR}/src/decode/*.cpp ${PROJECT_SOURCE_DIR}/src/formats/gltf_*.cpp)
foreach(_f pipeline/scene_file pipeline/dataset pipeline/render_sections pipeline/decode_job pipeline/skin_pose
           pipeline/skin_material formats/atomic_file formats/frame_reader render/scene_geometry render/skinning
           render/material render/texture render/studio_rig)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${_f}.cpp)
    list(APPEND _slice ${PROJECT_SOURCE_DIR}/src/${_f}.cpp)
  endif()
endforeach()

if(GT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GT_FUZZ needs clang (libFuzzer): configure with --preset fuzz or CXX=clang++-14")
  endif()
  set(_fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_library(gt_fuzz_slice STATIC ${_slice})
  target_include_directories(gt_fuzz_slice PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(gt_fuzz_slice PRIVATE ${_fuzz_flags})
  target_link_libraries(gt_fuzz_slice PUBLIC TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json Imath::Imath
                        OpenImageIO::OpenImageIO OpenEXR::OpenEXR OpenEXR::OpenEXRCore
                        TBB::tbb)  # TBB: render/skinning's parallel vertex loop
  add_custom_target(fuzzers)
  foreach(_t IN LISTS GT_FUZZ_TARGETS)
    add_executable(fuzz_${_t} fuzz_${_t}.cpp)
    target_compile_options(fuzz_${_t} PRIVATE ${_fuzz_flags})
    target_link_options(fuzz_${_t} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${_t} PRIVATE gt_fuzz_slice)
    target_compile_definitions(fuzz_${_t} PRIVATE GT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(fuzzers fuzz_${_t})
  endforeach()
else()
  foreach(_t IN LISTS GT_FUZZ_TARGETS)
    add_executable(fuzz_replay_${_t} fuzz_${_t}.cpp replay_main.cpp)
    target_compile_options(fuzz_replay_${_t} PRIVATE ${GT_WARNINGS})
    target_link_libraries(fuzz_replay_${_t} PRIVATE gt_pipeline)
    # The link map names every archive member the replay pulls in: the slice must hold each one.
    target_link_options(fuzz_replay_${_t} PRIVATE "LINKER:-Map=${CMAKE_CURRENT_BINARY_DIR}/fuzz_replay_${_t}.map")
    list(APPEND _maps ${CMAKE_CURRENT_BINARY_DIR}/fuzz_replay_${_t}.map)
    target_compile_definitions(fuzz_replay_${_t} PRIVATE GT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_test(NAME fuzz.replay.${_t}
             COMMAND fuzz_replay_${_t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${_t})
    set_tests_properties(fuzz.replay.${_t} PROPERTIES LABELS fuzz TIMEOUT 300)
  endforeach()
  add_test(NAME fuzz.slice_covers_replays
           COMMAND ${CMAKE_COMMAND} "-DSLICE=${_slice}" "-DMAPS=${_maps}" -DSRC=${PROJECT_SOURCE_DIR}/src
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_slice.cmake)
  set_tests_properties(fuzz.slice_covers_replays PROPERTIES LABELS fuzz)
endif()
