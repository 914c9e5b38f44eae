add_executable(radio_bridge main.cc)
target_link_libraries(radio_bridge PRIVATE common)
