# fdir_topic: list, echo and measure the rate of the topics of a running team (ros2 topic / uXMS style).
add_library(fdir_topic_catalogue STATIC topic_catalogue.cc)
target_include_directories(fdir_topic_catalogue PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdir_topic_catalogue PUBLIC fdir_transport PRIVATE nlohmann_json::nlohmann_json)

add_executable(fdir_topic main.cc)
target_link_libraries(fdir_topic PRIVATE fdir_topic_catalogue fdir_runtime nlohmann_json::nlohmann_json)
install(TARGETS fdir_topic)
