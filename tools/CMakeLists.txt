add_executable(semroad semroad.cc)
target_link_libraries(semroad PRIVATE semroad_sim)
