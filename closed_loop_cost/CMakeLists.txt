add_executable(closed_loop_cost main.cc)
target_link_libraries(closed_loop_cost PRIVATE common)
