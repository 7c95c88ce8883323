# Authoring and benchmark programs; they link the project's libraries rather than re-implement them.
# Each tools/<name>.cpp becomes build/tools/<name>.
# Golden-image comparison (Cycles' rule), used by compare_images and the golden tests.
add_library(gt_golden STATIC ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden_compare.cpp
                             ${CMAKE_CURRENT_SOURCE_DIR}/golden/image_metrics.cpp)
target_include_directories(gt_golden PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(gt_golden PRIVATE ${GT_WARNINGS})
target_link_libraries(gt_golden PUBLIC gt_formats OpenImageIO::OpenImageIO)

file(GLOB _tools CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_t IN LISTS _tools)
  get_filename_component(_n ${_t} NAME_WE)
  add_executable(${_n} ${_t})
  target_compile_options(${_n} PRIVATE ${GT_WARNINGS})
  target_link_libraries(${_n} PRIVATE gt_pipeline gt_golden CLI11::CLI11 TBB::tbb)
endforeach()
find_package(benchmark CONFIG QUIET)
# bench_decode (decoder timing) uses Google Benchmark and reads models/decoding.json from the source tree.
if(TARGET bench_decode)
  target_link_libraries(bench_decode PRIVATE benchmark::benchmark)
  target_compile_definitions(bench_decode PRIVATE GT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
# bench_skin_update (per-frame skinning + Embree update of a skinned hand) defaults to scenes/skin-counting.json.
if(TARGET bench_skin_update)
  target_link_libraries(bench_skin_update PRIVATE benchmark::benchmark)
  target_compile_definitions(bench_skin_update PRIVATE GT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
# eval_decode (decoder accuracy on labelled landmark folders) defaults to models/decoding.json of the source tree.
if(TARGET eval_decode)
  target_compile_definitions(eval_decode PRIVATE GT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
