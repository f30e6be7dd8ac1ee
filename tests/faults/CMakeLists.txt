# `crisp bench faults` through the binary: every case meets its expectation (checked here a
# second time, case by case), and a wrong expectation makes the command fail.
crisp_add_test(test_fault_campaign test_fault_campaign.cpp)
target_link_libraries(test_fault_campaign PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_fault_campaign PRIVATE CRISP_BINARY="$<TARGET_FILE:crisp>")
add_dependencies(test_fault_campaign crisp)

# The short soak: `crisp run` 30 s in real time with a log; every tick has its row. Label
# soak (not unit): it takes its 30 s whatever the machine.
add_executable(test_soak test_soak.cpp)
target_link_libraries(test_soak PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(test_soak PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(test_soak PRIVATE CRISP_BINARY="$<TARGET_FILE:crisp>")
add_dependencies(test_soak crisp)
add_test(NAME soak_short COMMAND test_soak)
set_tests_properties(soak_short PROPERTIES LABELS soak TIMEOUT 180 COST 100)

# The fault-injecting backend wrapper on its own; it allocates nothing per tick either.
crisp_add_test(test_fault_injecting_backend test_fault_injecting_backend.cpp)
target_link_libraries(test_fault_injecting_backend PRIVATE crisp_allocation_counter crisp::loop)
