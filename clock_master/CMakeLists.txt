add_executable(clock_master master_main.cc)
target_link_libraries(clock_master PRIVATE common)
add_executable(clock_client client_main.cc)
target_link_libraries(clock_client PRIVATE common)
