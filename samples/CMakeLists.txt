add_executable(paper_tables paper_tables.cpp)
target_link_libraries(paper_tables PRIVATE fisheyetri)

# Real-data samples; they default to the data shipped in data/ (override with --data).
foreach(sample wadham omnidir_chessboard)
  add_executable(${sample} ${sample}.cpp)
  target_link_libraries(${sample} PRIVATE fisheyetri)
  target_compile_definitions(${sample} PRIVATE FISHEYETRI_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endforeach()
