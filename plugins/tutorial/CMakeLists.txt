# The tutorial plugin of docs/writing-a-stage.md: a noisy source, a low-pass
# filter and a checker. The filter is a plain library, tested alone.
add_library(alight_tutorial_algorithms INTERFACE)
target_include_directories(alight_tutorial_algorithms INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

alight_add_plugin(tutorial SOURCES tutorial_stages.cpp LIBS alight_tutorial_algorithms nlohmann_json::nlohmann_json)
