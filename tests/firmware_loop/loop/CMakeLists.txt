# Tests of the real-time loop (firmware_loop/src/loop); `crisp run` is tested in tests/cli.
crisp_add_test(test_mailbox test_mailbox.cpp)
target_link_libraries(test_mailbox PRIVATE crisp::loop)

crisp_add_test(test_loop test_loop.cpp)
target_link_libraries(test_loop PRIVATE crisp::loop)

# The gripper in the loop, with an analytic finger plant.
crisp_add_test(test_loop_gripper test_loop_gripper.cpp)
target_link_libraries(test_loop_gripper PRIVATE crisp::loop)

# The log CSV's column table and the writer that follows it.
crisp_add_test(test_log_schema test_log_schema.cpp)
target_link_libraries(test_log_schema PRIVATE crisp::loop)

crisp_add_test(test_targets test_targets.cpp)
target_link_libraries(test_targets PRIVATE crisp::loop)

# End to end: the loop, the controller with the shipped presets and the MuJoCo plant.
crisp_add_test(test_loop_sim test_loop_sim.cpp)
target_link_libraries(test_loop_sim PRIVATE crisp::loop crisp::presets)

crisp_add_test(test_loop_allocation test_loop_allocation.cpp)
target_link_libraries(test_loop_allocation PRIVATE crisp_allocation_counter crisp::loop crisp::presets)

# The fault-injecting backend wrapper on its own; it allocates nothing per tick either.
crisp_add_test(test_fault_injecting_backend test_fault_injecting_backend.cpp)
target_link_libraries(test_fault_injecting_backend PRIVATE crisp_allocation_counter crisp::loop)

# Deadlines: the tick period, overruns and the deadlines they skip.
crisp_add_test(test_deadlines test_deadlines.cpp)
target_link_libraries(test_deadlines PRIVATE crisp::loop)

crisp_add_test(test_latency_histogram test_latency_histogram.cpp)
target_link_libraries(test_latency_histogram PRIVATE crisp::loop)

# The safe state's torque and the loop's ramp to it.
crisp_add_test(test_safe_state test_safe_state.cpp)
target_link_libraries(test_safe_state PRIVATE crisp::loop)

# The watchdog's expiry of wrench and stiffness targets, through the CRISP controller.
crisp_add_test(test_watchdog_expiry test_watchdog_expiry.cpp)
target_link_libraries(test_watchdog_expiry PRIVATE crisp::loop crisp::presets)

# End to end: a fast motion on the MuJoCo plant where the Coriolis term's sign shows.
crisp_add_test(test_coriolis_end_to_end test_coriolis_end_to_end.cpp)
target_link_libraries(test_coriolis_end_to_end PRIVATE crisp::loop crisp::presets)
# The hard layer below the controller: torque and torque-rate clamps in every mode, the
# joint-velocity fault, refused targets and parameter changes.
crisp_add_test(test_hard_limits test_hard_limits.cpp)
target_link_libraries(test_hard_limits PRIVATE crisp::loop crisp::presets)

# The reference through target trajectories (action chunks) and their checks.
crisp_add_test(test_reference_trajectory test_reference_trajectory.cpp)
target_link_libraries(test_reference_trajectory PRIVATE crisp::loop)

# Trajectories end to end: chunks, feed-forward, interpolated scripts, the watchdog after them.
crisp_add_test(test_loop_trajectory test_loop_trajectory.cpp)
target_link_libraries(test_loop_trajectory PRIVATE crisp::loop crisp::presets)
