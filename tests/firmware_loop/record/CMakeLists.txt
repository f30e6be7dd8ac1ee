# Episode recording: the recorder's parts and the HDF5 layout read back by h5py (Debian's
# /usr/bin/python3), and no heap on the loop thread while recording (crisp record and
# --record-episodes through the binary: tests/cli).
crisp_add_test(test_record test_record_parts.cpp)
target_link_libraries(test_record PRIVATE crisp::record)

crisp_add_test(test_record_allocation test_record_allocation.cpp)
target_link_libraries(test_record_allocation PRIVATE crisp_allocation_counter crisp::record
                                                     crisp::presets)

crisp_add_test(test_control_stream test_control_stream.cpp)
target_link_libraries(test_control_stream PRIVATE crisp::record)

crisp_add_test(test_resized_frames test_resized_frames.cpp)
target_link_libraries(test_resized_frames PRIVATE crisp::record crisp_allocation_counter)
