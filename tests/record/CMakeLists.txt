# Episode recording: the recorder's parts and the HDF5 layout read back by h5py (Debian's
# /usr/bin/python3), crisp record and --record-episodes through the crisp binary (--fast),
# and no heap on the loop thread while recording.
crisp_add_test(test_record test_record_parts.cpp test_record_cli.cpp)
target_link_libraries(test_record PRIVATE crisp::record nlohmann_json::nlohmann_json)
target_compile_definitions(test_record PRIVATE CRISP_BINARY="$<TARGET_FILE:crisp>")
add_dependencies(test_record crisp)

crisp_add_test(test_record_allocation test_record_allocation.cpp)
target_link_libraries(test_record_allocation PRIVATE crisp_allocation_counter crisp::record
                                                     crisp::presets)
target_include_directories(test_record_allocation PRIVATE ${CMAKE_SOURCE_DIR}/tests/loop)
