add_executable(paper_tables paper_tables.cpp)
target_link_libraries(paper_tables PRIVATE fisheyetri)

# Real-data samples; they default to the data shipped in data/ (override with --data).
foreach(sample wadham omnidir_chessboard)
  add_executable(${sample} ${sample}.cpp)
  target_link_libraries(${sample} PRIVATE fisheyetri ${FISHEYETRI_OPENCV_REFERENCE_LIBS})  # cv::omnidir, calib3d
  target_compile_definitions(${sample} PRIVATE FISHEYETRI_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endforeach()

# The README's C++ example, as written there (test/python/test_readme.py checks that the two agree);
# ctest runs it from the repository root.
add_executable(readme_example readme_example.cpp)
target_link_libraries(readme_example PRIVATE fisheyetri)
if(FISHEYETRI_BUILD_TESTS)
  add_test(NAME ReadmeCppExample COMMAND readme_example WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
