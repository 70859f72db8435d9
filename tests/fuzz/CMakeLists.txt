# One libFuzzer target over the table of readers (preset "fuzz": clang,
# -fsanitize=fuzzer,address,undefined); KINFRAME_FUZZ_READER picks the reader.
add_executable(fuzz_readers "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_readers.cpp")
target_link_libraries(fuzz_readers PRIVATE kinframe_core)
target_link_options(fuzz_readers PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
