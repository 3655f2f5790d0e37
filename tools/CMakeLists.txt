add_executable(semroad semroad.cc)
target_link_libraries(semroad PRIVATE semroad_sim nlohmann_json::nlohmann_json)
