# One GoogleTest executable per module folder; each links only what that module may use, so the
# target graph itself shows the decoder never links motion or render (docs/architecture.md).
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

set(GT_SOURCE_DIR ${PROJECT_SOURCE_DIR})

function(gt_test_suite name)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*_test.cpp)
  if(NOT _src)
    return()
  endif()
  add_executable(test_${name} ${_src})
  target_link_libraries(test_${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(test_${name} PRIVATE ${GT_WARNINGS})
  target_compile_definitions(test_${name} PRIVATE
    GT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GT_BINARY_DIR="${PROJECT_BINARY_DIR}"
    GT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  gtest_discover_tests(test_${name} WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${name})
endfunction()

gt_test_suite(common   gt_common)
gt_test_suite(hand     gt_hand)
gt_test_suite(motion   gt_motion gt_hand)
gt_test_suite(decode   gt_decode)
gt_test_suite(denoise  gt_denoise)
gt_test_suite(render   gt_render gt_hand)
gt_test_suite(formats  gt_formats gt_render gt_hand)
gt_test_suite(pipeline gt_pipeline)
gt_test_suite(app      gt_app)
if(TARGET gt_golden)
  gt_test_suite(tools  gt_golden)
endif()

# Command-line tests (shell scripts under tests/cli/) run the real binary.
file(GLOB _cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(_t IN LISTS _cli_tests)
  get_filename_component(_n ${_t} NAME_WE)
  add_test(NAME cli.${_n} COMMAND bash ${_t} $<TARGET_FILE:gesturetrace> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(cli.${_n} PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
endforeach()
