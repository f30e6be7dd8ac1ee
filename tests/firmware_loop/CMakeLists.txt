# Tests of firmware_loop/, one folder per part (its include/crisp/<part> and src/<part>).
add_subdirectory(loop)
add_subdirectory(can)
add_subdirectory(dds)
add_subdirectory(teleop)
add_subdirectory(record)
add_subdirectory(view)
