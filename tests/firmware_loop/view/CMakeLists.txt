# The live view's server (firmware_loop/src/view) without a browser; the page in a browser
# through the binary: tests/cli.
crisp_add_test(test_view_server test_view_server.cpp)
target_link_libraries(test_view_server PRIVATE crisp::view)
target_compile_definitions(test_view_server PRIVATE CRISP_THREE_JS_DIR="${CRISP_THREE_JS_DIR}")

# No heap on the loop thread with three pages reading the view.
crisp_add_test(test_view_allocation test_view_allocation.cpp)
target_link_libraries(test_view_allocation PRIVATE crisp_allocation_counter crisp::view
                                                   crisp::presets)
target_compile_definitions(test_view_allocation PRIVATE CRISP_THREE_JS_DIR="${CRISP_THREE_JS_DIR}")
